"""Seconds per `Driver` evaluation: a fused updater's policies acting in one ensemble call per
step against one torchrl `ProbabilisticActor` call per policy and step.

    python benchmarks/evaluation.py --threads 1 --rounds 3 --runs 5 --episodes 1

K APT-RL runs (HalfCheetah damping T1, the paper's 200x4 networks, the shipped source) in one
`FusedUpdater`: the evaluation steps 2K policies (K target actors, K sources), each in its own
sub-env of one torchrl `SerialEnv`, for `--episodes` deterministic 1000-step episodes. The two
variants alternate `--rounds` times in one process; the table gives the median seconds per
evaluation, the env's share (the same `SerialEnv` stepped with fixed actions) and the ratio.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
import warnings
from pathlib import Path

import torch
from loop import make_run

from aptrl_torchrl.run import Driver, make_updater
from aptrl_torchrl.run.evaluation import evaluate_policies


def timed(function) -> float:
    start = time.perf_counter()
    function()
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--episodes", type=int, default=1)
    args = parser.parse_args()
    warnings.filterwarnings("ignore")
    torch.set_num_threads(args.threads)
    with tempfile.TemporaryDirectory() as tmp:
        runs = [make_run("apt", seed, Path(tmp), "cpu") for seed in range(args.runs)]
        driver = Driver([make_updater(runs)], progress_bar=False)
        policies = [getattr(run.evaluator, name) for run, name in driver.evaluated]
        common = (driver.eval_env, driver.eval_envs, policies, args.episodes, 0)
        fixed = torch.zeros(driver.eval_env.action_spec.shape)
        variants = {
            "one call per policy": lambda: evaluate_policies(*common),
            "one ensemble call": lambda: evaluate_policies(
                *common, batched_actions=driver._batched_actions()
            ),
            "env steps alone": lambda: evaluate_policies(
                *common, batched_actions=[(range(len(policies)), lambda obs: fixed)]
            ),
        }
        seconds: dict[str, list[float]] = {name: [] for name in variants}
        for _ in range(args.rounds):
            for name, variant in variants.items():
                seconds[name].append(timed(variant))
        driver._close()
    steps = len(policies) * args.episodes * 1000
    base = statistics.median(seconds["one call per policy"])
    print(
        f"threads={args.threads} rounds={args.rounds} runs={args.runs} policies={len(policies)} "
        f"episodes={args.episodes} ({steps} policy-steps per evaluation)"
    )
    print(f"{'variant':<22}{'s/eval':>9}{'ms/step':>9}{'vs one call per policy':>24}")
    for name, values in seconds.items():
        median = statistics.median(values)
        print(f"{name:<22}{median:>9.1f}{1000 * median / steps:>9.2f}{base / median:>23.2f}x")


if __name__ == "__main__":
    main()
