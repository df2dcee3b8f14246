"""Seconds per `Driver` evaluation and per policy-episode, against a plain gymnasium loop.

    python benchmarks/evaluation.py --threads 1 --rounds 3 --runs 5 --episodes 5

K APT-RL runs (HalfCheetah damping T1, the paper's 200x4 networks, the shipped source) in one
`FusedUpdater`: an evaluation steps 2K policies (K target actors, K sources) for `--episodes`
deterministic 1000-step episodes each. Variants, alternating `--rounds` times in one process:

* ``plain gymnasium``: one policy-episode in a plain gymnasium loop (`env_steps.plain_env`:
  `gym.make`, the task's damping set on the model) with a plain torch actor of the same
  size: the reference cost;
* ``serial (before)``: the previous evaluation: a torchrl `SerialEnv` of 2K sub-envs, the
  episodes one after another, the ensemble acting for all 2K policies at each step;
* ``vector (now)``: `Driver.evaluate_groups`: all 2K x episodes episodes in one gymnasium
  vector env under torchrl, one ensemble call per step;
* ``vector, env alone``: the same vector env stepped with fixed actions.

The table gives the median seconds per evaluation, per policy-episode and its ratio to the
plain loop's policy-episode.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
import warnings
from pathlib import Path

import gymnasium as gym
import torch
from env_steps import plain_env
from loop import TASK, make_run
from torchrl.envs.utils import ExplorationType, set_exploration_type

from aptrl_torchrl import make_env
from aptrl_torchrl.run import Driver, make_updater
from aptrl_torchrl.run.driver import batched
from aptrl_torchrl.run.evaluation import evaluate_policies


def timed(function) -> float:
    start = time.perf_counter()
    function()
    return time.perf_counter() - start


def plain_actor(obs_dim: int, action_dim: int) -> torch.nn.Module:
    layers, width = [], obs_dim
    for _ in range(4):
        layers += [torch.nn.Linear(width, 200), torch.nn.ReLU()]
        width = 200
    return torch.nn.Sequential(*layers, torch.nn.Linear(width, 2 * action_dim))


@torch.no_grad()
def plain_episode(env: gym.Env, actor: torch.nn.Module, seed: int) -> float:
    """One deterministic episode: tanh of the actor's loc, a plain gymnasium loop."""
    obs, _ = env.reset(seed=seed)
    total, done = 0.0, False
    while not done:
        loc = actor(torch.as_tensor(obs, dtype=torch.float32))[: env.action_space.shape[0]]
        obs, reward, terminated, truncated, _ = env.step(torch.tanh(loc).numpy())
        total += reward
        done = terminated or truncated
    return total


@torch.no_grad()
def serial_evaluation(driver: Driver, envs: list, episodes: int, seed: int) -> torch.Tensor:
    """The previous `evaluate_policies`: a `SerialEnv` of one sub-env per policy, episodes
    in turn, the fused ensemble acting for every policy ([K, 1, obs] per group)."""
    env = batched(envs)
    groups = driver._batched_actions()
    returns = torch.zeros(len(envs), episodes)
    with set_exploration_type(ExplorationType.DETERMINISTIC):
        for i in range(episodes):
            for sub_env in envs:
                sub_env.set_seed(seed + i)
            state = env.reset()
            alive = torch.ones(len(envs), dtype=torch.bool)
            for _ in range(1000):
                actions = torch.empty(env.action_spec.shape)
                for rows, act in groups:
                    actions[rows] = act(state["observation"][rows].unsqueeze(1)).squeeze(1)
                state["action"] = actions
                transition, state = env.step_and_maybe_reset(state)
                returns[:, i] += transition["next", "reward"].reshape(-1) * alive
                alive &= ~transition["next", "done"].reshape(-1)
                if not alive.any():
                    break
    env.close()
    return returns


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--episodes", type=int, default=5)
    parser.add_argument("--skip-serial", action="store_true", help="not the previous path")
    args = parser.parse_args()
    warnings.filterwarnings("ignore")
    torch.set_num_threads(args.threads)
    with tempfile.TemporaryDirectory() as tmp:
        runs = [
            make_run("apt", seed, Path(tmp), "cpu", 10**9, args.episodes)
            for seed in range(args.runs)
        ]
        driver = Driver([make_updater(runs)], progress_bar=False)
        policies = len(driver.evaluated)
        ((_, vector_env),) = driver.eval_groups
        serial_envs = [make_env(TASK) for _ in range(policies)]
        raw_env = plain_env()
        spec = runs[0].env
        actor = plain_actor(
            spec.observation_spec["observation"].shape[-1], spec.action_spec.shape[-1]
        )
        fixed = torch.zeros(policies, args.episodes, spec.action_spec.shape[-1])
        s = runs[0].settings.eval
        variants = {
            "plain gymnasium": (1, lambda: plain_episode(raw_env, actor, 1000)),
            "vector (now)": (policies * args.episodes, driver.evaluate_groups),
            "vector, env alone": (
                policies * args.episodes,
                lambda: evaluate_policies(
                    vector_env,
                    [None] * policies,
                    s.episodes,
                    s.seed,
                    s.max_steps,
                    [(range(policies), lambda obs: fixed)],
                ),
            ),
        }
        if not args.skip_serial:
            variants["serial (before)"] = (
                policies * args.episodes,
                lambda: serial_evaluation(driver, serial_envs, args.episodes, 1000),
            )
        seconds: dict[str, list[float]] = {name: [] for name in variants}
        for _ in range(args.rounds):
            for name, (_, variant) in variants.items():
                seconds[name].append(timed(variant))
        driver._close()
    plain = statistics.median(seconds["plain gymnasium"])
    print(
        f"threads={args.threads} rounds={args.rounds} runs={args.runs} policies={policies} "
        f"episodes={args.episodes} (1000-step episodes, {policies * args.episodes} per evaluation)"
    )
    print(f"{'variant':<20}{'s/eval':>9}{'s/policy-episode':>18}{'vs plain':>10}")
    for name, (count, _) in variants.items():
        median = statistics.median(seconds[name])
        each = median / count
        print(f"{name:<20}{median:>9.2f}{each:>18.3f}{each / plain:>9.2f}x")


if __name__ == "__main__":
    main()
