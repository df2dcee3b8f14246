"""End-to-end frames/s of the training loop (`Driver`): SAC and APT-RL eager, APT-RL fast, K runs.

    python benchmarks/loop.py --threads 2 --rounds 3 --frames 500 --ensemble 4

Each variant is the project's own loop on HalfCheetah damping T1 (the paper's 200x4 networks,
batch 64, UTD 1, the shipped source for APT-RL), with evaluation pushed past the measured
frames:

* ``sac``: one scratch-SAC run, `EagerUpdater` (torchrl `SACLoss`, Adam, `SoftUpdate`);
* ``apt``: one APT-RL run, `EagerUpdater` (torchrl `APTLoss`, `fast=false`);
* ``apt-fast``: one APT-RL run, `FusedUpdater` (`fast=true`);
* ``apt-fast-K``: K APT-RL runs, one `FusedUpdater` (`seeds=[...]`); frames/s counts all runs;
* with `--compile`, ``apt-fast-c`` and ``apt-fast-K-c``: the same with `compile=true` (the
  compile is paid in the warm-up, and timed there).

Variants alternate in chunks of `--frames` frames per run, `--rounds` times, after a warm-up
past the random frames; the table gives total frames/s, the time split into env (env steps and
acting), buffer (extends), update (sampling, losses, backward, Adam, target update) and eval
(with `--eval-interval`: the scripts' evaluation of the target and source actors), the
update's and the evaluation's shares of the loop, and each variant's ratio to ``apt-fast``.
With `--env-steps`, the env-step cost of the batched envs against a plain gymnasium loop is
printed first (`env_steps.py`, for N = 1 and K).
"""

from __future__ import annotations

import argparse
import tempfile
import time
import warnings
from pathlib import Path

import torch
from env_steps import env_step_table

from aptrl_torchrl import make_env
from aptrl_torchrl.checkpoint import resolve_source
from aptrl_torchrl.run import (
    CollectSettings,
    Driver,
    EvalSettings,
    LogSettings,
    Run,
    RunSettings,
    SACSettings,
    build_apt_loss,
    build_sac_loss,
    make_updater,
)

TASK = "halfcheetah/damping/T1"
SAC = SACSettings()  # the paper's 200x4


def make_run(
    algorithm: str,
    seed: int,
    folder: Path,
    device: str,
    eval_interval: int | None = None,
    eval_episodes: int = 5,
) -> Run:
    evaluation = EvalSettings(interval=10**9, episodes=eval_episodes, max_steps=10)
    if eval_interval:  # the scripts' evaluation: deterministic episodes of up to 1000 steps
        evaluation = EvalSettings(interval=eval_interval, episodes=eval_episodes)
    settings = RunSettings(
        task=TASK,
        seed=seed,
        algorithm=algorithm,
        device=device,
        collect=CollectSettings(10**9, 50, init_random_frames=100),
        eval=evaluation,
        log=LogSettings(wandb_mode="disabled"),
    )
    env = make_env(TASK, seed=seed)
    torch.manual_seed(seed)
    if algorithm == "sac":
        loss, actor = build_sac_loss(env, SAC)
    else:
        loss, actor = build_apt_loss(env, resolve_source(TASK), SAC)
    source = None if algorithm == "sac" else loss.source_actor_network
    return Run(settings, folder / f"{algorithm}{seed}", loss, actor, env=env, source_actor=source)


def build(name: str, runs: int, folder: Path, device: str, eval_interval: int | None) -> Driver:
    algorithm = "sac" if name == "sac" else "apt"
    members = [
        make_run(algorithm, seed, folder / name, device, eval_interval) for seed in range(runs)
    ]
    fast, compile = name.startswith("apt-fast"), name.endswith("-c")
    driver = Driver([make_updater(members, fast=fast, compile=compile)], progress_bar=False)
    driver.start()
    return driver


def advance(driver: Driver, frames: int) -> float:
    """Step `driver` by `frames` frames per run; the wall time it took."""
    start_frames, start = driver.frames, time.perf_counter()
    while driver.frames - start_frames < frames:
        driver.step()
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--frames", type=int, default=500, help="frames per run and chunk")
    parser.add_argument("--ensemble", type=int, default=0, help="also K runs in one driver")
    parser.add_argument("--device", default="cpu", help="cpu | cuda | auto")
    parser.add_argument("--skip-eager", action="store_true", help="only the fused variants")
    parser.add_argument(
        "--eval-interval",
        type=int,
        default=None,
        help="include evaluation (5 episodes of 1000 steps, target and source) every N frames",
    )
    parser.add_argument("--env-steps", action="store_true", help="print env_steps.py first")
    parser.add_argument("--compile", action="store_true", help="also the compiled fused variants")
    args = parser.parse_args()
    warnings.filterwarnings("ignore")
    torch.set_num_threads(args.threads)
    if args.env_steps:
        env_step_table(sorted({1, args.ensemble or 1}), args.rounds)
    variants = {} if args.skip_eager else {"sac": 1, "apt": 1}
    variants["apt-fast"] = 1
    if args.ensemble:
        variants[f"apt-fast-{args.ensemble}"] = args.ensemble
    if args.compile:
        variants.update({f"{name}-c": runs for name, runs in variants.items() if "fast" in name})
    with tempfile.TemporaryDirectory() as tmp:
        drivers = {
            name: build(name, runs, Path(tmp), args.device, args.eval_interval)
            for name, runs in variants.items()
        }
        warmups = {}
        for name, driver in drivers.items():  # past the random frames, and a warm-up
            warmups[name] = advance(driver, 300)
            driver.timings.clear()
        walls = dict.fromkeys(drivers, 0.0)
        for _ in range(args.rounds):
            for name, driver in drivers.items():
                walls[name] += advance(driver, args.frames)
    frames_each = args.rounds * args.frames
    device = drivers["apt-fast"].runs[0].device
    print(
        f"threads={args.threads} rounds={args.rounds} frames/chunk/run={args.frames} "
        f"device={device} eval every {args.eval_interval or 'never'}"
    )
    columns = ("frames/s", "env", "buffer", "update", "eval", "update %", "eval %", "vs fast")
    columns += ("warm-up",)
    print(f"{'variant':<12}" + "".join(f"{c:>9}" for c in columns))
    base = frames_each / walls["apt-fast"]
    for name, driver in drivers.items():
        rate = frames_each * len(driver.runs) / walls[name]
        t = driver.timings
        share, eval_share = t["update"] / walls[name], t["eval"] / walls[name]
        print(
            f"{name:<12}{rate:>9.1f}{t['env']:>8.1f}s{t['buffer']:>8.1f}s{t['update']:>8.1f}s"
            f"{t['eval']:>8.1f}s{100 * share:>8.1f}%{100 * eval_share:>8.1f}%{rate / base:>8.2f}x"
            f"{warmups[name]:>8.1f}s"
        )


if __name__ == "__main__":
    main()
