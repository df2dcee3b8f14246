"""The losses a run trains, built from typed settings: scratch SAC, SAC from a source checkpoint
(fine-tuning, zero-shot) and APT-RL. Each returns the loss and the actor that acts and is
evaluated; the value estimator (TD(0), `SACSettings.gamma`) is made here."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import torch
from torchrl.envs import EnvBase
from torchrl.modules import ProbabilisticActor, ValueOperator
from torchrl.objectives import SACLoss

from ..checkpoint import build_critic, load_qvalue_params, load_source, load_source_critic
from ..models import make_actor, make_critic
from ..objectives import APTLoss
from .settings import SACSettings


def make_actor_critic(
    env: EnvBase, hidden: tuple[int, ...] | list[int]
) -> tuple[ProbabilisticActor, ValueOperator]:
    """A fresh `make_actor` policy and `make_critic` Q-network for `env`'s specs."""
    obs_size = env.observation_spec["observation"].shape[-1]
    actor = make_actor(obs_size, env.action_spec, hidden)
    critic = make_critic(obs_size, env.action_spec.shape[-1], hidden)
    return actor, critic


def sac_options(sac: SACSettings, env: EnvBase) -> dict[str, Any]:
    """`SACLoss` constructor options: a twin critic with a delayed (target) copy."""
    return {
        "num_qvalue_nets": 2,
        "loss_function": sac.loss_function,
        "alpha_init": sac.alpha_init,
        "fixed_alpha": sac.fixed_alpha,
        "action_spec": env.action_spec,
        "delay_qvalue": True,
    }


def _with_estimator(loss: SACLoss, sac: SACSettings) -> SACLoss:
    loss.make_value_estimator(gamma=sac.gamma)
    return loss


def build_sac_loss(env: EnvBase, sac: SACSettings) -> tuple[SACLoss, ProbabilisticActor]:
    """Scratch SAC: fresh actor and twin critic of `sac.hidden` widths."""
    actor, critic = make_actor_critic(env, sac.hidden)
    return _with_estimator(SACLoss(actor, critic, **sac_options(sac, env)), sac), actor


def build_source_sac_loss(
    env: EnvBase, source: str | Path, sac: SACSettings
) -> tuple[SACLoss, ProbabilisticActor]:
    """SAC whose actor and twin critic start exactly from a checkpoint (fine-tuning, zero-shot).

    The checkpoint's widths are used (not `sac.hidden`); its specs must match `env`. The target
    critic starts equal to the critic.
    """
    actor, info = load_source(source, env)
    loss = SACLoss(actor, build_critic(info), **sac_options(sac, env))
    params = load_qvalue_params(source)
    for name in ("qvalue_network_params", "target_qvalue_network_params"):
        loss._modules[name].data.update_(params)
    return _with_estimator(loss, sac), actor


def build_apt_loss(
    env: EnvBase, source: str | Path | list[str | Path], sac: SACSettings, **apt_options: Any
) -> tuple[APTLoss, ProbabilisticActor]:
    """APT-RL: fresh target actor and twin critic of `sac.hidden` widths, the source actor of
    the checkpoint `source` (and, for the default `source_critic="own"`, its twin critic), or
    of each checkpoint of a list (several sources); `apt_options` are `APTLoss`'s
    (``beta``, ``advantage``, ``j2``, ...)."""
    paths = list(source) if isinstance(source, (list, tuple)) else [source]
    source_actors = [load_source(path, env)[0] for path in paths]
    actor, critic = make_actor_critic(env, sac.hidden)
    own = apt_options.get("source_critic", "own") == "own"
    if own and apt_options.get("sync_source", True):
        critics, params = zip(*(load_source_critic(path) for path in paths), strict=True)
        one = len(paths) == 1
        apt_options = {
            **apt_options,
            "source_qvalue_network": critics[0] if one else list(critics),
            "source_qvalue_params": params[0] if one else list(params),
        }
    sources = source_actors[0] if len(paths) == 1 else source_actors
    loss = APTLoss(actor, critic, sources, **apt_options, **sac_options(sac, env))
    return _with_estimator(loss, sac), actor


def make_optimizer(
    loss: torch.nn.Module, lr: float, group_lrs: dict[str, float] | None = None
) -> torch.optim.Optimizer:
    """One Adam over all trainable loss parameters.

    `group_lrs` maps a parameter-name prefix (e.g. ``"log_alpha"``,
    ``"source_actor_network_params"``) to its own learning rate; the rest use `lr`.
    """
    group_lrs = group_lrs or {}
    groups: dict[str, list[torch.nn.Parameter]] = {prefix: [] for prefix in group_lrs}
    groups[""] = []
    for name, param in loss.named_parameters():
        if param.requires_grad:
            prefix = next((p for p in group_lrs if name.startswith(p)), "")
            groups[prefix].append(param)
    lrs = {"": lr, **group_lrs}
    return torch.optim.Adam(
        [{"params": params, "lr": lrs[prefix]} for prefix, params in groups.items() if params]
    )
