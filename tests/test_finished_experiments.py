"""The finished experiments stay reproducible: each shipped experiment's cell, composed from
today's command line, gives the config its committed runs saved. A changed default that an
experiment's old cells do not pin fails here, not in a rerun months later."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import pytest
import yaml
from omegaconf import OmegaConf

from aptrl_torchrl.experiments import Experiment
from aptrl_torchrl.run.saved_config import source_frames, with_options_before

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "trainers"))
from script_support.sweep_commands import script_arguments  # noqa: E402

# keys that name a run rather than configure it, that only reach its output, or that change
# only its speed (`compile`: equal within float rounding, tests/test_fused_update.py)
NOT_CONFIG = {
    "task",
    "seed",
    "seeds",
    "resume",
    "progress_bar",
    "threads",
    "device",
    "hydra",
    "commit",
    "compile",
}
FINISHED = sorted(
    p.stem
    for p in (ROOT / "trainers" / "config" / "experiment").glob("*.yaml")
    if any((ROOT / "results" / p.stem).glob("**/seed*/config.yaml"))
)


def effective(cfg: dict[str, Any], script: str) -> dict[str, Any]:
    """`cfg` flattened to dotted keys as its run used them: an APT-RL config with the options
    it predates filled in, `source_frames`' null as its frame count, the floor's critic only
    where the floor is on, and the sources' rate reference only where it can act (several
    sources and no random warm-up frames)."""
    conf = OmegaConf.create(cfg)
    if script == "apt":
        conf = with_options_before(conf)
        conf.collector.source_frames = source_frames(conf.collector)
        if not conf.source_floor:
            del conf["source_floor_critic"]
        several = OmegaConf.is_list(conf.source) and len(conf.source) > 1
        if not several or conf.collector.source_frames < conf.collector.init_random_frames:
            del conf["rate_reference"]
    flat: dict[str, Any] = {}

    def walk(node: Any, prefix: str) -> None:
        for key, value in node.items():
            if isinstance(value, dict):
                walk(value, f"{prefix}{key}.")
            else:
                flat[f"{prefix}{key}"] = value

    walk(OmegaConf.to_container(conf, resolve=True), "")
    return {k: v for k, v in flat.items() if k.split(".")[0] not in NOT_CONFIG}


@pytest.mark.parametrize("name", FINISHED)
def test_each_finished_cell_composes_to_the_config_its_runs_saved(name):
    from hydra import compose, initialize_config_dir

    results = ROOT / "results" / name
    with initialize_config_dir(str(ROOT / "trainers" / "config"), version_base=None):
        sweep = compose("sweep", [f"experiment={name}"])
        experiment = Experiment.from_dict(OmegaConf.to_container(sweep.experiment, resolve=True))
        composed: dict[str, dict[str, Any]] = {}  # per algorithm: its task enters `task` only
        checked, differences = 0, []
        for job in experiment.jobs():
            task, algorithm = job.task, job.algorithm.name
            saved = sorted((results / task / algorithm).glob("seed*/config.yaml"))
            if not saved:
                continue
            arguments = script_arguments(job)
            script = Path(arguments[0]).stem
            if algorithm not in composed:
                cfg = OmegaConf.to_container(compose(script, arguments[1:]))
                composed[algorithm] = effective(cfg, script)
            ran = effective(yaml.safe_load(saved[0].read_text()), script)
            now = composed[algorithm]
            checked += 1
            differences += [
                f"{task}/{algorithm}: {key} ran {ran.get(key, '<absent>')!r}, "
                f"now {now.get(key, '<absent>')!r}"
                for key in sorted(set(ran) | set(now))
                if ran.get(key, "<absent>") != now.get(key, "<absent>")
            ]
    assert checked, f"{name}: no saved config under {results}"
    assert not differences, "\n".join(differences)
