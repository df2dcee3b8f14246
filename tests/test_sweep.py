"""Sweeps: the grid's expansion, skipping and resuming, and Ray giving the local results."""

from __future__ import annotations

import csv
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from omegaconf import OmegaConf

from aptrl_torchrl.experiments import Experiment, merge_overrides

ROOT = Path(__file__).resolve().parents[1]

GRID = {
    "name": "grid",
    "frames": 300,
    "seeds": [0, 1, 2],
    "overrides": ["eval.interval=100"],
    "algorithms": {
        "sac": {"script": "sac"},
        "ppo": {"script": "repaint", "fused": False, "overrides": ["eval.interval=200"]},
        "zeroshot": {"script": "zeroshot", "seeds": [0]},
    },
    "grid": [
        {
            "tasks": ["halfcheetah/damping/T1", "halfcheetah/damping/T2"],
            "algorithms": ["sac", "ppo", "zeroshot"],
        }
    ],
}


def test_grid_expands_into_fused_and_per_seed_jobs():
    jobs = Experiment.from_dict(GRID).jobs()
    assert len(jobs) == 2 * (1 + 3 + 1)
    sac, ppo, zeroshot = jobs[0], jobs[1], jobs[4]
    assert ppo.seeds == (0,)  # per seed: not fused
    assert (
        sac.seeds == (0, 1, 2) and str(sac.folder) == "grid/halfcheetah/damping/T1/sac/seeds0_1_2"
    )
    assert zeroshot.seeds == (0,)


def test_the_trainers_command_lines_of_a_job():
    """`HydraCommands`: a fused job's seeds, the budget and the merged overrides; resuming
    keeps the run folder and raises the budget only."""
    from script_support.sweep_commands import HydraCommands, script_arguments

    jobs = Experiment.from_dict(GRID).jobs()
    sac, ppo = jobs[0], jobs[1]
    arguments = script_arguments(sac)
    assert arguments[:2] == ["trainers/sac.py", "task=halfcheetah/damping/T1"]
    assert "seeds=[0,1,2]" in arguments and "collector.total_frames=300" in arguments
    assert "seed=0" in script_arguments(ppo)
    assert script_arguments(ppo)[-1] == "eval.interval=200"  # the algorithm's replaces the common
    assert "eval.interval=100" not in script_arguments(ppo)
    commands = HydraCommands("python")
    folder = Path("runs/x")
    assert commands.start(sac, folder) == ["python", *arguments, "hydra.run.dir=runs/x"]
    assert commands.resume(sac, folder) == [
        "python",
        "trainers/sac.py",
        "resume=runs/x",
        "collector.total_frames=300",
        "hydra.run.dir=runs/x/.launch",
    ]


def test_only_pending_seeds_make_jobs():
    experiment = Experiment.from_dict(GRID)
    pending = {cell: [] for cell in experiment.cells}
    pending[("halfcheetah/damping/T2", "sac")] = [2]
    (job,) = experiment.jobs(pending)
    assert job.seeds == (2,) and job.run_folder(2) == job.folder


@pytest.mark.parametrize(
    "change, message",
    [
        ({"grid": [{"tasks": ["halfcheetah/damping/T1"], "algorithms": ["nope"]}]}, "nope"),
        ({"algorithms": {"sac": {"script": "train"}}}, "unknown script"),
        ({"seeds": [1, 1]}, "distinct"),
        ({"frames": 0}, "positive"),
        ({"script_overrides": {"train": ["a=1"]}}, "script_overrides names"),
    ],
)
def test_bad_experiments_are_refused(change, message):
    with pytest.raises(ValueError, match=message):
        Experiment.from_dict({**GRID, **change})


def test_script_overrides_come_before_each_cells_own():
    """`script_overrides` pins a setting for every cell of one script (an experiment made
    before a default changed); a cell that sets the key itself keeps its own."""
    grid = {**GRID, "script_overrides": {"repaint": ["x=0", "eval.interval=5"]}}
    algorithms = Experiment.from_dict(grid).algorithms
    assert algorithms["ppo"].overrides == ("x=0", "eval.interval=200")
    assert algorithms["sac"].overrides == ()


def test_overrides_merge_by_key():
    assert merge_overrides(["a=1", "b=2"], ["a=3"]) == ("b=2", "a=3")
    with pytest.raises(ValueError, match="key=value"):
        merge_overrides(["novalue"])


def test_only_and_only_tasks_choose_the_cells(tmp_path, capsys):
    """A dry run (in process) lists only the chosen cells; an unknown task is refused."""
    from helpers import launch_in_process

    options = [f"results_root={tmp_path}", "dry_run=true", "experiment=halfcheetah_slice1"]
    options.append("only=[apt_authors,sac]")
    assert (
        launch_in_process("sweep", tmp_path, [*options, "only_tasks=[halfcheetah/reward/T1]"])
        is None
    )
    stdout = capsys.readouterr().out
    jobs = [line.split(" seeds=")[0].strip() for line in stdout.splitlines() if "seeds=" in line]
    assert jobs == ["halfcheetah/reward/T1 sac", "halfcheetah/reward/T1 apt_authors"]
    bad = launch_in_process("sweep", tmp_path, [*options, "only_tasks=[halfcheetah/reward/T9]"])
    assert isinstance(bad, SystemExit) and "only_tasks names unknown tasks" in str(bad.code)


def sweep(tmp_path: Path, name: str, *options: str) -> subprocess.CompletedProcess:
    cmd = [
        sys.executable,
        "trainers/sweep.py",
        "experiment=smoke",
        f"runs_root={tmp_path / name / 'runs'}",
        f"results_root={tmp_path / name / 'results'}",
        *options,
    ]
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    return done


def result_files(root: Path) -> dict[str, object]:
    """Every run's results, wall times and ids left out (they differ between any two runs)."""
    files: dict[str, object] = {}
    for path in sorted(p for p in root.rglob("*") if p.is_file() and p.name != "jobs.csv"):
        key = str(path.relative_to(root))
        if path.name == "metrics.csv":
            with path.open() as f:
                files[key] = [
                    {k: v for k, v in r.items() if k != "wall_time"} for r in csv.DictReader(f)
                ]
        elif path.name == "summary.json":
            summary = json.loads(path.read_text())
            files[key] = {
                k: v for k, v in summary.items() if k not in ("wall_time_s", "driver_seconds")
            }
        else:
            files[key] = path.read_text()
    return files


@pytest.fixture(scope="module")
def local_sweep(tmp_path_factory) -> Path:
    tmp = tmp_path_factory.mktemp("sweeps")
    sweep(tmp, "local", "workers=2")
    return tmp


RUNS = {f"halfcheetah/damping/T1/{cell}/seed{seed}" for cell in ("sac", "ppo") for seed in (0, 1)}


def test_sweep_writes_each_runs_results_and_skips_them_next_time(local_sweep):
    results = local_sweep / "local" / "results" / "smoke"
    files = result_files(results)
    runs = {k: v for k, v in files.items() if "/seed" in k}
    assert {Path(k).parent.as_posix() for k in runs} == RUNS
    assert len(runs) == len(RUNS) * 3
    similarity = files["similarity/halfcheetah-damping_seed0.csv"].splitlines()
    assert similarity[0] == "family,task,target,seed,variant,xi_p,xi_r"
    assert len(similarity) == 1 + 4 * 4  # four targets, four variants
    for key, summary in files.items():
        if key.endswith("summary.json"):
            assert summary["status"] == "completed" and summary["frames"] >= 400
    ppo = files["halfcheetah/damping/T1/ppo/seed0/metrics.csv"]
    assert [int(r["frames"]) for r in ppo] == [0, 200, 400]  # no source samples counted
    with (results / "jobs.csv").open() as f:
        assert [row["state"] for row in csv.DictReader(f)] == ["started"] * 4
    again = sweep(local_sweep, "local")
    assert "4 runs done, 0 jobs to run" in again.stdout


def test_a_finished_sweep_records_the_grid_it_was_last_given(local_sweep, tmp_path):
    """With every cell done, a narrower grid still rewrites experiment.yaml, which the report
    reads as the planned cells: no cell shows as "not run yet" after it was dropped."""
    shutil.copytree(local_sweep / "local", tmp_path / "narrow", symlinks=True)
    planned = tmp_path / "narrow" / "results" / "smoke" / "experiment.yaml"

    def grid() -> list:
        return OmegaConf.to_container(OmegaConf.load(planned).grid)

    assert grid()[0]["algorithms"] == ["sac", "ppo"]
    narrow = "experiment.grid=[{tasks:[halfcheetah/damping/T1],algorithms:[sac]}]"
    assert "0 jobs to run" in sweep(tmp_path, "narrow", narrow).stdout
    assert grid()[0]["algorithms"] == ["sac"]


def test_a_raised_budget_resumes_the_runs(local_sweep, tmp_path):
    shutil.copytree(local_sweep / "local", tmp_path / "more", symlinks=True)
    before = result_files(tmp_path / "more" / "results" / "smoke")
    sweep(tmp_path, "more", "experiment.frames=600", "only=[sac]")
    after = result_files(tmp_path / "more" / "results" / "smoke")
    for seed in (0, 1):
        key = f"halfcheetah/damping/T1/sac/seed{seed}/metrics.csv"
        assert [int(r["frames"]) for r in after[key]] == [0, 200, 400, 600]
        assert after[key][:3] == before[key]  # continued, not restarted
    with (tmp_path / "more" / "results" / "smoke" / "jobs.csv").open() as f:
        assert [row["state"] for row in csv.DictReader(f)][-1] == "resumed"


def test_a_local_ray_instance_gives_the_local_launchers_results(local_sweep, tmp_path):
    pytest.importorskip("ray")
    sweep(tmp_path, "ray", "launcher=ray", "ray.num_cpus=2", "only=[sac]")
    local = result_files(local_sweep / "local" / "results" / "smoke")
    ray = result_files(tmp_path / "ray" / "results" / "smoke")
    assert len(ray) == 2 * 3 + 2  # sac's two seeds, the similarity table, experiment.yaml
    assert ray == {key: local[key] for key in ray}


@pytest.mark.parametrize(
    "name", sorted(p.stem for p in (ROOT / "trainers" / "config" / "experiment").glob("*.yaml"))
)
def test_every_shipped_experiment_names_known_tasks_and_existing_checkpoints(name):
    """A typo in a shipped experiment (an undefined algorithm, an unknown task, a checkpoint
    that is not there) fails here, not hours into a sweep."""
    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    from aptrl_torchrl.tasks import get_task

    with initialize_config_dir(str(ROOT / "trainers" / "config"), version_base=None):
        cfg = compose("sweep", [f"experiment={name}"])
    experiment = Experiment.from_dict(OmegaConf.to_container(cfg.experiment, resolve=True))
    assert experiment.cells
    for task, algorithm in experiment.cells:
        get_task(task)
        for override in experiment.algorithms[algorithm].overrides:
            key, _, value = override.partition("=")
            if key in ("source", "checkpoint"):
                for path in value.strip("[]").split(","):
                    assert (ROOT / path).is_file(), f"{name}: {algorithm} names {path}"


def test_a_jobs_row_names_the_commit_its_runs_started_at():
    """The commit comes from the runs' config.yaml, written when they started, not from the
    sweep's checkout when the job ends (it may have moved on)."""
    from sweep import run_commit

    from aptrl_torchrl.experiments.jobs import JobOutcome

    job = Experiment.from_dict(GRID).jobs()[0]
    files = {f"grid/t/sac/seed{s}/config.yaml": b"seed: 0\ncommit: abc123\n" for s in (0, 1)} | {
        "grid/t/sac/seed0/metrics.csv": b"frames\n0\n"
    }
    assert run_commit(JobOutcome(job, "started", 0, 1.0, "host", files)) == "abc123"
    assert run_commit(JobOutcome(job, "started", 0, 1.0, "host", {})) is None
