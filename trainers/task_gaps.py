"""One-step next-state gap of each target against its source, from a fixed bank of states.

    python trainers/task_gaps.py states=200 seed=0

For each family, a bank of states comes from random-action rollouts of the source (seeded).
From each (state, action) pair, every task of the family steps once; the table gives the mean
and median L2 distance of the target's next observation to the source's, and the mean absolute
reward difference (the HalfCheetah reward family changes the reward only).
"""

from __future__ import annotations

from typing import Any

import hydra
import numpy as np
import torch
from omegaconf import DictConfig
from script_support.cli import exit_on_help, script

from aptrl_torchrl.tasks import LEVELS, make_env

FAMILIES = ("halfcheetah/damping", "halfcheetah/reward", "ant/legs", "humanoid/body")


def state_bank(family: str, count: int, seed: int) -> list[tuple[np.ndarray, np.ndarray, Any]]:
    """(qpos, qvel, action) triples visited by random actions in the family's source."""
    env = make_env(f"{family}/source", seed=seed)
    gym_env = env.base_env._env.unwrapped
    generator = torch.Generator().manual_seed(seed)
    bank, td = [], env.reset()
    low, high = env.action_spec.space.low, env.action_spec.space.high
    while len(bank) < count:
        action = low + (high - low) * torch.rand(low.shape, generator=generator)
        bank.append((gym_env.data.qpos.copy(), gym_env.data.qvel.copy(), action))
        td = env.step(td.set("action", action))["next"]
        if td["done"].any() or len(bank) % 100 == 0:  # fresh episodes keep the bank diverse
            td = env.reset()
    return bank


def one_step(task: str, bank) -> tuple[torch.Tensor, torch.Tensor]:
    """Next observations and rewards of `task` from each (state, action) of the bank."""
    env = make_env(task, seed=0)
    td = env.reset()
    gym_env = env.base_env._env.unwrapped
    observations, rewards = [], []
    for qpos, qvel, action in bank:
        gym_env.set_state(qpos, qvel)
        nxt = env.step(td.clone().set("action", action))["next"]
        observations.append(nxt["observation"])
        rewards.append(nxt["reward"])
    return torch.stack(observations), torch.stack(rewards)


def family_gaps(family: str, count: int, seed: int) -> dict[str, tuple[float, float, float]]:
    """Per target: mean and median next-state L2 gap, mean absolute reward gap."""
    bank = state_bank(family, count, seed)
    source_obs, source_reward = one_step(f"{family}/source", bank)
    gaps = {}
    for level in LEVELS[1:]:
        obs, reward = one_step(f"{family}/{level}", bank)
        distance = (obs - source_obs).norm(dim=-1)
        reward_gap = (reward - source_reward).abs().mean().item()
        gaps[level] = (distance.mean().item(), distance.median().item(), reward_gap)
    return gaps


@hydra.main(config_path="config", config_name="task_gaps", version_base=None)
@script
def main(cfg: DictConfig) -> None:
    print(f"states={cfg.states} seed={cfg.seed}")
    print("next-state L2 gap: mean / median; reward gap: mean |r_T - r_S|")
    print(f"{'family':<21}{'target':<8}{'state mean':>12}{'state median':>14}{'reward':>10}")
    for family in FAMILIES:
        for level, (mean, median, reward) in family_gaps(family, cfg.states, cfg.seed).items():
            print(f"{family:<21}{level:<8}{mean:>12.4f}{median:>14.4f}{reward:>10.4f}")


if __name__ == "__main__":
    exit_on_help("task_gaps", __doc__)
    main()
