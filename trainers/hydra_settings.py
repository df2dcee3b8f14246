"""The scripts' one reader of Hydra configs: config keys in, the library's typed settings and
`Run`s out. The library itself never reads a config key."""

from __future__ import annotations

import functools
import shutil
import sys
import uuid
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import hydra
import torch
import yaml
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, ListConfig, OmegaConf
from torchrl.envs import EnvBase

from aptrl_torchrl.analysis.relative_transfer import TauOptions
from aptrl_torchrl.checkpoint import resolve_source
from aptrl_torchrl.run import (
    CollectSettings,
    Driver,
    EvalSettings,
    LogSettings,
    OptimSettings,
    Run,
    RunResult,
    RunSettings,
    SACSettings,
    resume,
)
from aptrl_torchrl.run.driver import NonFiniteLossError
from aptrl_torchrl.run.loggers import BACKENDS, make_logger
from aptrl_torchrl.run.metrics import format_summary
from aptrl_torchrl.run.streams import stream_seed
from aptrl_torchrl.run.updaters import Updater
from aptrl_torchrl.tasks import get_task, list_tasks, make_env, register_tasks

# `${run_id:}` in the run folders' names: unique per launch (several in one second included)
OmegaConf.register_new_resolver("run_id", lambda: uuid.uuid4().hex[:8], use_cache=True)

# APTLoss options under `loss:` (trainers/config/apt.yaml)
APT_OPTIONS = (
    "advantage",
    "j2",
    "beta_reduction",
    "beta_max",
    "beta_grad",
    "sync_source",
    "source_critic",
    "source_update_start",
    "return_guard",
    "update_order",
)


class ConfigError(ValueError):
    """A config value the scripts refuse before building anything."""


def validate(cfg: DictConfig, algorithm: str = "sac") -> None:
    """Check the config before anything is built: seeds, threads, task and every typed
    setting (frames, intervals, episodes, rates, device), and an APT-RL source's file."""
    seeds = cfg.get("seeds")
    if seeds is not None and (
        not isinstance(seeds, Sequence) or len(seeds) == 0 or len(set(seeds)) != len(seeds)
    ):
        raise ConfigError(f"seeds must be null or a non-empty list of distinct ints, got {seeds}.")
    if int(cfg.threads) < 1:
        raise ConfigError(f"threads must be >= 1, got {cfg.threads}.")
    if cfg.get("logger", "wandb") not in BACKENDS:
        raise ConfigError(f"logger must be one of {BACKENDS}, got {cfg.logger!r}.")
    register_config_tasks(cfg)
    get_task(cfg.task)
    eval_settings(cfg)
    if "optim" in cfg and "utd" in cfg.optim:  # the off-policy scripts
        run_settings(cfg, seeds_of(cfg)[0], algorithm, actor_choice=algorithm == "apt")
        sac_settings(cfg)
    if cfg.get("source") is not None or algorithm in ("apt", "finetune", "zeroshot", "repaint"):
        path = source_path(cfg)
        if not path.is_file():
            raise ConfigError(f"source={cfg.source}: no such checkpoint file ({path}).")


_ARTIFACTS = {".hydra", "config.yaml", "summary.json", "logs", "wandb", "scratch"}


def _only_artifacts(folder: Path) -> bool:
    """Whether `folder` holds nothing but what a run writes before its first evaluation."""
    for entry in folder.iterdir():
        if entry.suffix == ".log" or entry.name in _ARTIFACTS:
            continue
        if entry.is_dir() and entry.name.startswith("seed") and _only_artifacts(entry):
            continue
        return False
    return not any(folder.rglob("metrics.csv"))


def script(main: Callable[[DictConfig], Any]) -> Callable[[DictConfig], Any]:
    """Wrap a script's main: a bad config, source or task exits with one line (`error: ...`),
    and a run folder with no evaluation in it is removed, so a failed start leaves nothing."""

    @functools.wraps(main)
    def wrapper(cfg: DictConfig) -> Any:
        folder = output_folder()
        try:
            return main(cfg)
        except (ValueError, FileNotFoundError, FileExistsError, NonFiniteLossError) as error:
            _remove_if_unused(folder)
            raise SystemExit(f"error: {error}") from None
        except Exception:
            _remove_if_unused(folder)
            raise

    return wrapper


def _remove_if_unused(folder: Path) -> None:
    """Remove a run folder without evaluations, and the empty folders above it (up to `runs`
    under the launch directory)."""
    cwd, folder = Path.cwd().resolve(), folder.resolve()
    if not folder.is_dir() or folder == cwd or not _only_artifacts(folder):
        return
    shutil.rmtree(folder, ignore_errors=True)
    for parent in folder.parents:
        if parent == cwd or cwd not in parent.parents or any(parent.iterdir()):
            break
        parent.rmdir()


CONFIG_DIR = Path(__file__).resolve().parent / "config"


def _documented_keys(path: Path) -> list[str]:
    """`key = default  # comment` lines of a config file, keys dotted by their sections."""
    lines, sections = [], []
    for raw in path.read_text().splitlines():
        text = raw.split("#", 1)
        body, comment = text[0].rstrip(), text[1].strip() if len(text) > 1 else ""
        if not body.strip() and comment and lines and raw.startswith("   "):
            lines[-1] += " " + comment  # a comment continued on the next line
            continue
        if not body.strip() or body.lstrip().startswith("-"):
            continue
        indent = (len(body) - len(body.lstrip())) // 2
        key, _, value = body.strip().partition(":")
        sections = sections[:indent]
        if not value.strip():  # a section
            sections.append(key)
            continue
        name = ".".join([*sections, key])
        if name.startswith("hydra"):
            continue
        lines.append(f"  {name} = {value.strip()}" + (f"    # {comment}" if comment else ""))
    return lines


def exit_on_help(config_name: str, description: str) -> None:
    """`--help`: the script's description, every option with its default and comment (from
    the config files, the shared ones first), and the valid task names; then exit."""
    if not {"--help", "-h"} & set(sys.argv[1:]):
        return
    config = CONFIG_DIR / f"{config_name}.yaml"
    files = [config]
    if "- off_policy" in config.read_text():
        files.insert(0, CONFIG_DIR / "off_policy.yaml")
    print(description.strip(), "\n\nOptions (key=value; defaults shown):")
    for path in files:
        print(f"from {path.relative_to(CONFIG_DIR.parent)}:")
        print("\n".join(_documented_keys(path)))
    text = "".join(path.read_text() for path in files)
    groups = {
        "preset": " | ".join(p.stem for p in sorted((CONFIG_DIR / "preset").glob("*.yaml"))),
        "tasks": " | ".join(p.stem for p in sorted((CONFIG_DIR / "tasks").glob("*.yaml"))),
        "experiment": " | ".join(
            p.stem for p in sorted((CONFIG_DIR / "experiment").glob("*.yaml"))
        ),
    }
    shown = [f"{group}={names}" for group, names in groups.items() if f"- {group}:" in text]
    if shown:
        print("\n" + "; ".join(shown))
    if "\ntask:" in text:
        print("\nTasks: " + ", ".join(list_tasks()) + ", or any gymnasium env id.")
    raise SystemExit(0)


def positional_argument(key: str, many: bool = False) -> None:
    """Accept `script.py VALUE` for `script.py key=VALUE` (with `many`: every leading value,
    as `key=[...]`): arguments that are no override (no `=`) and no flag."""
    values = []
    while len(sys.argv) > 1 + len(values) and _positional(sys.argv[1 + len(values)]):
        values.append(sys.argv[1 + len(values)])
        if not many:
            break
    if values:
        quoted = ",".join("'" + v.replace("'", "\\'") + "'" for v in values)
        sys.argv[1 : 1 + len(values)] = [f"{key}=[{quoted}]" if many else f"{key}={quoted}"]


def input_folder(cfg: DictConfig, script: str, what: str) -> Path:
    """`cfg.folder` (an analysis script's input, relative to the launch directory): refused
    with a one-line hint when missing or not a folder."""
    if cfg.folder is None:
        raise ConfigError(f"give {what}: python trainers/{script}.py <folder>.")
    folder = Path(hydra.utils.to_absolute_path(cfg.folder))
    if not folder.is_dir():
        raise ConfigError(f"folder={cfg.folder}: no such folder.")
    return folder


def _positional(argument: str) -> bool:
    return "=" not in argument and not argument.startswith("-")


def register_config_tasks(cfg: DictConfig) -> None:
    """The tasks of the selected task file (`tasks=<name>`: `config/tasks/<name>.yaml`, or
    `<folder>/tasks/<name>.yaml` with `hydra.searchpath=[file://<folder>]`)."""
    if cfg.get("tasks"):
        register_tasks(OmegaConf.to_container(cfg.tasks, resolve=True))


def output_folder() -> Path:
    return Path(HydraConfig.get().runtime.output_dir)


def seeds_of(cfg: DictConfig) -> list[int]:
    """`seeds` (K runs in one process) or `[seed]`."""
    seeds = [int(s) for s in cfg.seeds] if cfg.get("seeds") else [int(cfg.seed)]
    if len(set(seeds)) != len(seeds):
        raise ValueError(f"seeds must be distinct, got {seeds}.")
    return seeds


def sac_settings(cfg: DictConfig) -> SACSettings:
    loss = cfg.loss
    return SACSettings(
        hidden=tuple(cfg.model.hidden),
        gamma=loss.gamma,
        loss_function=loss.loss_function,
        alpha_init=loss.alpha_init,
        fixed_alpha=loss.fixed_alpha,
    )


def source_frames(collector: DictConfig) -> int:
    """APT-RL's warm-up frames that act with the source actor (the first ones):
    `collector.source_frames`, null for half of `init_random_frames`; 0 where the script has
    no such key (SAC, fine-tuning)."""
    frames = collector.get("source_frames", 0)
    return collector.init_random_frames // 2 if frames is None else int(frames)


def run_settings(
    cfg: DictConfig,
    seed: int,
    algorithm: str,
    tracked: Sequence[str] = (),
    actor_choice: bool = False,
) -> RunSettings:
    """The off-policy scripts' `RunSettings` for one seed; `actor_choice`: an APT-RL run, which
    takes `collector.behaviour`, `deploy` and `init_target` (its scratch sibling keeps the
    target actor, from scratch)."""
    optim = cfg.optim
    behaviour = cfg.collector.get("behaviour", "target") if actor_choice else "target"
    return RunSettings(
        task=cfg.task,
        seed=seed,
        algorithm=algorithm,
        device=cfg.device,
        collect=CollectSettings(
            total_frames=cfg.collector.total_frames,
            frames_per_batch=cfg.collector.frames_per_batch,
            init_random_frames=cfg.collector.init_random_frames,
            learning_starts=cfg.collector.get("learning_starts"),
            source_frames=source_frames(cfg.collector),
            behaviour=behaviour,
        ),
        optim=OptimSettings(
            lr=optim.lr,
            alpha_lr=optim.alpha_lr,
            source_lr=optim.get("source_lr"),
            utd=optim.utd,
            batch_size=cfg.buffer.batch_size,
            buffer_size=cfg.buffer.size,
            target_update_rate=cfg.loss.target_update_rate,
            grad_clip=optim.grad_clip,
        ),
        eval=eval_settings(cfg),
        log=LogSettings(cfg.log_interval, cfg.wandb.mode, cfg.wandb.project),
        tracked=tuple(tracked),
        deploy=cfg.get("deploy", "target") if actor_choice else "target",
        init_target=cfg.get("init_target", "scratch") if actor_choice else "scratch",
    )


def eval_settings(cfg: DictConfig) -> EvalSettings:
    e = cfg.eval
    return EvalSettings(
        interval=e.interval, episodes=e.episodes, seed=e.seed, max_steps=e.max_steps
    )


def source_path(cfg: DictConfig) -> Path:
    """`cfg.source` (relative to the launch directory), or the task's shipped source."""
    source = None if cfg.source is None else hydra.utils.to_absolute_path(cfg.source)
    return resolve_source(cfg.task, source)


def apt_options(cfg: DictConfig) -> dict[str, Any]:
    """`APTLoss` options from the `loss` section."""
    beta = cfg.loss.beta
    return {
        "beta": beta if beta == "advantage" else float(beta),
        **{key: cfg.loss[key] for key in APT_OPTIONS},
    }


def tau_options(cfg: DictConfig) -> TauOptions:
    return TauOptions(cfg.tau.threshold, cfg.tau.last_k, cfg.tau.tolerance)


def run_folders(cfg: DictConfig, base: Path) -> list[Path]:
    """One folder per seed: `base` itself for one run, `base/seed<k>` for several."""
    seeds = seeds_of(cfg)
    return [base] if len(seeds) == 1 else [base / f"seed{seed}" for seed in seeds]


def scratch_seeds(cfg: DictConfig, seeds: Sequence[int]) -> list[int]:
    """Scratch siblings' seeds: `tau.scratch_seed` (+ k for the k-th run), or seed + 1000."""
    if cfg.tau.scratch_seed is None:
        return [seed + 1000 for seed in seeds]
    return [int(cfg.tau.scratch_seed) + k for k in range(len(seeds))]


# what `resume=` may change in a run's saved config (the budget, the progress bar)
RESUME_APPLIES = ("collector.total_frames", "progress_bar")


def apply_resume_overrides(saved: DictConfig, overrides: Sequence[str], folder: Path) -> None:
    """Apply the command line's `RESUME_APPLIES` overrides to a resumed run's saved config;
    an override that repeats a saved value is accepted, any other is refused (a resumed run
    continues exactly as it was launched)."""
    for override in overrides:
        key, _, text = override.lstrip("+~").partition("=")
        if key == "resume" or key.startswith("hydra."):
            continue
        value = yaml.safe_load(text) if text else None
        if key in RESUME_APPLIES:
            OmegaConf.update(saved, key, value, merge=False)
            continue
        current = OmegaConf.select(saved, key, default=None)
        if isinstance(current, DictConfig | ListConfig):
            current = OmegaConf.to_container(current, resolve=True)
        if current != value:
            raise ConfigError(
                f"resume={folder} continues its runs exactly as they were launched: "
                f"{key}={text} differs from the saved {key}={current!r}. Only "
                f"{', '.join(RESUME_APPLIES)} may change on resume; launch a new run for "
                "other settings."
            )


class Launch:
    """Where a script's runs live and what they continue: a fresh launch in Hydra's output
    folder, or `resume=<folder>`, which continues the runs of that folder exactly (from its
    `resume.pt`, with its saved config; `collector.total_frames=` may extend the budget, other
    settings are refused: `apply_resume_overrides`)."""

    def __init__(self, cfg: DictConfig) -> None:
        self.payload = None
        if not cfg.get("resume"):
            self.cfg, self.folder = cfg, output_folder()
            return
        self.folder = Path(hydra.utils.to_absolute_path(cfg.resume))
        self.payload = resume.read(self.folder / "resume.pt")
        saved = OmegaConf.create(self.payload["extra"]["config"])
        apply_resume_overrides(saved, HydraConfig.get().overrides.task, self.folder)
        saved.resume = str(self.folder)
        _remove_if_unused(output_folder())  # this launch's own (unused) Hydra folder
        self.cfg = saved

    @property
    def resuming(self) -> bool:
        return self.payload is not None


def build_runs(
    cfg: DictConfig,
    algorithm: str,
    build_loss: Callable[[EnvBase], tuple[Any, Any]],
    tracked: Sequence[str] = (),
    source_eval: bool = False,
    siblings_of: Sequence[Run] | None = None,
    launch: Launch | None = None,
) -> list[Run]:
    """One `Run` per seed of `cfg` (its `config.yaml`, logger, env and `build_loss(env)`'s loss,
    initialised under the run's seed), in the launch folder (default: Hydra's output folder).

    `source_eval`: also evaluate the loss's source actor (APT-RL). `siblings_of`: one scratch
    sibling per run, in `<run>/scratch` with `scratch_seeds`, CSV logs only.
    """
    register_config_tasks(cfg)
    base = output_folder() if launch is None else launch.folder
    resuming = launch is not None and launch.resuming
    if siblings_of is None:
        seeds, folders = seeds_of(cfg), run_folders(cfg, base)
    else:
        seeds = scratch_seeds(cfg, [run.seed for run in siblings_of])
        folders = [run.folder / "scratch" for run in siblings_of]
    runs = []
    for seed, folder in zip(seeds, folders, strict=True):
        settings = run_settings(cfg, seed, algorithm, tracked, actor_choice=source_eval)
        folder.mkdir(parents=True, exist_ok=True)
        config = OmegaConf.to_container(cfg, resolve=True)
        config.update(seed=seed, seeds=None)
        OmegaConf.save(OmegaConf.create(config), folder / "config.yaml")
        mode = cfg.wandb.mode if siblings_of is None else "disabled"
        name = f"{algorithm}-{cfg.task}-s{seed}"
        group = f"{algorithm}-{cfg.task}-{output_folder().name}" if len(seeds) > 1 else None
        logger = make_logger(folder, name, config, mode, cfg.wandb.project, group, cfg.logger)
        env = make_env(cfg.task, seed=stream_seed(seed, "env"))
        torch.manual_seed(stream_seed(seed, "init"))
        loss, actor = build_loss(env)
        source = loss.source_actor_network if source_eval else None
        runs.append(
            Run(
                settings,
                folder,
                loss,
                actor,
                env=env,
                source_actor=source,
                logger=logger,
                resuming=resuming,
            )
        )
    return runs


def train(
    cfg: DictConfig,
    updaters: Sequence[Updater],
    hooks: Sequence = (),
    shown: int | None = None,
    launch: Launch | None = None,
) -> list[RunResult]:
    """The `Driver` over `updaters`; prints the first `shown` runs' folders and summaries.

    With a `launch`, the driver writes `<launch folder>/resume.pt` at every evaluation and, when
    resuming, starts from it. An interrupted run exits with 128 + the signal's number (130 for
    SIGINT, 143 for SIGTERM).
    """
    kwargs: dict[str, Any] = {}
    if launch is not None:
        config = OmegaConf.to_container(cfg, resolve=True)
        kwargs = {"resume_file": launch.folder / "resume.pt", "resume_extra": {"config": config}}
    driver = Driver(updaters, hooks, progress_bar=cfg.progress_bar, **kwargs)
    if launch is not None and launch.resuming:
        driver.load(launch.payload)
    results = driver.train()
    print_results(results[:shown])
    if driver.stop_signal:
        raise SystemExit(128 + driver.stop_signal)
    return results


def print_results(results: Sequence[RunResult]) -> None:
    """Each run's folder and summary table."""
    for result in results:
        print(("Interrupted. " if result.interrupted else "") + f"Run folder: {result.folder}")
        print(format_summary(result.summary))
