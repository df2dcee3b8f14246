"""Milliseconds per sub-env step of N HalfCheetah damping-T1 envs, three ways:

    python benchmarks/env_steps.py --threads 1 --rounds 3 --sizes 1 5 10 50

* ``plain gymnasium``: N `gym.make` envs with the task's damping set on their models, each
  stepped in a Python loop with a numpy action: the reference;
* ``SerialEnv (before)``: a torchrl `SerialEnv` of N `make_env` envs, the `Driver`'s
  previous path (still its fallback for envs it cannot vectorise);
* ``vector (now)``: `vectorize` of N `make_env` envs: one gymnasium vector env under torchrl,
  the `Driver`'s path for collection, and `make_env(num_envs=N)` for evaluation.

The torchrl variants step with `step_and_maybe_reset` (as the Driver does) with fixed
actions, and every env is reset when its 1000-step episode ends. The sizes and variants
alternate `--rounds` times in one process; the table gives medians and the ratio to the plain
loop.
"""

from __future__ import annotations

import argparse
import statistics
import time
import warnings
from collections.abc import Callable

import gymnasium as gym
import numpy as np
import torch

from aptrl_torchrl import make_env
from aptrl_torchrl.run.driver import batched
from aptrl_torchrl.tasks import HALFCHEETAH_DAMPING, HALFCHEETAH_JOINTS, vectorize

TASK = "halfcheetah/damping/T1"


def plain_env() -> gym.Env:
    """`gym.make("HalfCheetah-v5")` with damping T1 set on its model: no torchrl at all."""
    env = gym.make("HalfCheetah-v5")
    model = env.unwrapped.model
    for joint, damping in zip(HALFCHEETAH_JOINTS, HALFCHEETAH_DAMPING["T1"], strict=True):
        model.dof_damping[model.jnt_dofadr[model.joint(joint).id]] = damping
    return env


def plain_stepper(n: int) -> Callable[[int], None]:
    envs = [plain_env() for _ in range(n)]
    for seed, env in enumerate(envs):
        env.reset(seed=seed)
    action = np.zeros(envs[0].action_space.shape, dtype=np.float32)

    def step(steps: int) -> None:
        for _ in range(steps):
            for env in envs:
                _, _, terminated, truncated, _ = env.step(action)
                if terminated or truncated:
                    env.reset()

    return step


def torchrl_stepper(env) -> Callable[[int], None]:
    state = env.reset()
    action = torch.zeros(env.action_spec.shape)

    def step(steps: int) -> None:
        nonlocal state
        for _ in range(steps):
            state["action"] = action
            _, state = env.step_and_maybe_reset(state)

    return step


def env_step_table(sizes: list[int], rounds: int, steps: int = 500) -> None:
    """Print ms per sub-env step for each size and variant (see the module docstring)."""
    steppers = {}
    for n in sizes:
        steppers[n, "plain gymnasium"] = plain_stepper(n)
        steppers[n, "SerialEnv (before)"] = torchrl_stepper(
            batched([make_env(TASK, seed=s) for s in range(n)])
        )
        steppers[n, "vector (now)"] = torchrl_stepper(
            vectorize([make_env(TASK, seed=s) for s in range(n)])
        )
    for step in steppers.values():
        step(20)  # warm-up
    ms: dict[tuple[int, str], list[float]] = {key: [] for key in steppers}
    for _ in range(rounds):
        for (n, name), step in steppers.items():
            start = time.perf_counter()
            step(steps)
            ms[n, name].append(1000 * (time.perf_counter() - start) / (steps * n))
    print(f"ms per sub-env step ({steps} batched steps x {rounds} rounds, medians)")
    print(f"{'N':>4}  {'variant':<20}{'ms/step':>9}{'vs plain':>10}")
    for n in sizes:
        plain = statistics.median(ms[n, "plain gymnasium"])
        for name in ("plain gymnasium", "SerialEnv (before)", "vector (now)"):
            median = statistics.median(ms[n, name])
            print(f"{n:>4}  {name:<20}{median:>9.3f}{median / plain:>9.2f}x")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--steps", type=int, default=500)
    parser.add_argument("--sizes", type=int, nargs="+", default=[1, 5, 10, 50])
    args = parser.parse_args()
    warnings.filterwarnings("ignore")
    torch.set_num_threads(args.threads)
    env_step_table(args.sizes, args.rounds, args.steps)


if __name__ == "__main__":
    main()
