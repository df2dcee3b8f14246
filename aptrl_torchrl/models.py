"""Actor and twin-critic networks for SAC-style agents (paper, appendix table `table:algo_params`).

The paper uses 4 hidden layers of 200 units for every network; both builders take the widths
as a tuple so that the usual 256x2 SAC is one argument away.
"""

from __future__ import annotations

from collections.abc import Sequence

import torch
from tensordict.nn import NormalParamExtractor, TensorDictModule
from torch import nn
from torchrl.data import TensorSpec
from torchrl.modules import MLP, ProbabilisticActor, TanhNormal, ValueOperator

PAPER_HIDDEN = (200, 200, 200, 200)
OBS_KEY = "observation"


def _float32_inputs(module: nn.Module, args: tuple) -> tuple:
    """Cast float64 observations (a torchrl `GymEnv` without `DoubleToFloat`) to float32."""
    return tuple(a.float() if torch.is_tensor(a) and a.dtype == torch.float64 else a for a in args)


def make_actor(
    observation_size: int,
    action_spec: TensorSpec,
    hidden: Sequence[int] = PAPER_HIDDEN,
    in_key: str = OBS_KEY,
    return_log_prob: bool = False,
) -> ProbabilisticActor:
    """A TanhNormal Gaussian policy pi(a|s) squashed into the action spec's box.

    `return_log_prob=True` writes the sampled action's log-prob (PPO's behaviour log-prob).
    """
    action_size = action_spec.shape[-1]
    net = nn.Sequential(
        MLP(
            in_features=observation_size,
            out_features=2 * action_size,
            num_cells=list(hidden),
            activation_class=nn.ReLU,
        ),
        NormalParamExtractor(scale_mapping="biased_softplus_1.0", scale_lb=1e-4),
    )
    net.register_forward_pre_hook(_float32_inputs)  # acts on float64 envs (plain GymEnv)
    module = TensorDictModule(net, in_keys=[in_key], out_keys=["loc", "scale"])
    return ProbabilisticActor(
        module,
        in_keys=["loc", "scale"],
        spec=action_spec,
        distribution_class=TanhNormal,
        distribution_kwargs={
            "low": action_spec.space.low,
            "high": action_spec.space.high,
            "tanh_loc": False,
        },
        return_log_prob=return_log_prob,
        default_interaction_type="random",
    )


def make_value(
    observation_size: int, hidden: Sequence[int] = PAPER_HIDDEN, in_key: str = OBS_KEY
) -> ValueOperator:
    """A state-value network V(s) (`state_value`), for PPO-style learners."""
    net = MLP(
        in_features=observation_size,
        out_features=1,
        num_cells=list(hidden),
        activation_class=nn.ReLU,
    )
    return ValueOperator(net, in_keys=[in_key])


def make_critic(
    observation_size: int,
    action_size: int,
    hidden: Sequence[int] = PAPER_HIDDEN,
    in_key: str = OBS_KEY,
) -> ValueOperator:
    """One Q(s, a) network; `SACLoss` clones it into the twin critic."""
    net = MLP(
        in_features=observation_size + action_size,
        out_features=1,
        num_cells=list(hidden),
        activation_class=nn.ReLU,
    )
    return ValueOperator(net, in_keys=[in_key, "action"])


def actor_network_widths(actor: ProbabilisticActor) -> list[int]:
    """The layer widths [in, h1, ..., out] of an actor built by `make_actor`."""
    linears = [m for m in actor.modules() if isinstance(m, nn.Linear)]
    return [linears[0].in_features] + [m.out_features for m in linears]
