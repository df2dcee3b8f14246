"""`RewardWeights`: re-weight a MuJoCo env's own reward terms (HalfCheetah reward targets)."""

from __future__ import annotations

import math

import torch
from tensordict import TensorDictBase
from torchrl.data import Unbounded
from torchrl.envs import GymEnv, Transform
from torchrl.envs.gym_like import default_info_dict_reader


def read_reward_terms(env: GymEnv, terms: list[str]) -> GymEnv:
    """Make `env` copy the info dict's reward terms (``reward_forward``, ...) into its output
    (one per sub-env for a batched env)."""
    keys = [f"reward_{t}" for t in terms]
    shape = env.batch_size  # as gymnasium gives: float64, one value per (sub-)env
    spec = {key: Unbounded(shape=shape, dtype=torch.float64) for key in keys}
    env.set_info_dict_reader(default_info_dict_reader(keys, spec=spec))
    return env


class RewardWeights(Transform):
    """reward = sum_k w_k * reward_k over the env's info terms, e.g. ``RewardWeights(forward=-1)``.

    Each weight multiplies the term as the env reports it (``info["reward_forward"]`` already
    carries the env's own `forward_reward_weight`), so all weights 1 give the env's reward
    when every term is named. The reward becomes exactly the weighted sum of the named terms.
    The base env must read the terms from its info dict: `read_reward_terms(env, [...])`
    (`aptrl_torchrl.make_env` does).
    """

    def __init__(self, **weights: float) -> None:
        if not weights:
            raise ValueError("RewardWeights needs at least one term, e.g. forward=1.0.")
        for term, weight in weights.items():
            if not math.isfinite(weight):
                raise ValueError(f"Weight of reward term {term!r} must be finite, got {weight}.")
        self.weights = dict(weights)
        super().__init__(in_keys=[f"reward_{t}" for t in weights], out_keys=["reward"])

    def _call(self, next_tensordict: TensorDictBase) -> TensorDictBase:
        reward = next_tensordict.get("reward")
        total = torch.zeros_like(reward)
        for term, weight in self.weights.items():
            key = f"reward_{term}"
            if key not in next_tensordict.keys():
                raise KeyError(
                    f"{key!r} is not in the env's output; call read_reward_terms(env, "
                    f"{list(self.weights)}) on the base env first."
                )
            total = total + weight * next_tensordict.get(key).reshape(reward.shape).to(reward)
        next_tensordict.set("reward", total)
        return next_tensordict

    def _reset(self, tensordict: TensorDictBase, tensordict_reset: TensorDictBase):
        return tensordict_reset

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.weights})"
