"""`REPAINTLoss`: representation and instance transfer on top of PPO (paper appendix `app:repaint`,
Algorithm `alg:repaint`; Tao et al., 2021).

* Representation transfer: on the target's own on-policy batch S, PPO's clipped objective plus
  the kickstarting term beta_k * E_{a~pi_S}[-log pi_theta(a|s)], a cross-entropy toward the source
  policy whose weight decays geometrically over iterations (`kickstart_decay`, see
  `next_iteration`). In loss form L_rep = -L_clip + beta_k L_aux is minimised.
* Instance transfer: on a batch S~ collected with the source policy, transitions whose advantage
  estimate is below `zeta` are dropped (`filter_instances`), and the rest are trained with the
  clipped ratio rho_theta = pi_theta(a|s) / pi_S(a|s), the ratio to the *source* policy (its
  log-prob is recomputed with the source actor), not to the old policy.
* The update theta <- theta + alpha_1 grad L_rep + alpha_2 grad L_ins: `loss_objective` and
  `loss_kickstart` carry `alpha_1`, `loss_instance` carries `alpha_2`; the critic is fitted on S
  only (`loss_critic` of the target batch).

No official REPAINT code is public; the defaults (beta_0 = 1, decay 0.9, zeta = 0, alpha_1 =
alpha_2 = 1, PPO's clip 0.2) are our choices, not checked against the REPAINT paper, and all are
configurable.
"""

from __future__ import annotations

from typing import Any

import torch
from tensordict import TensorDict, TensorDictBase
from tensordict.nn import ProbabilisticTensorDictSequential, TensorDictModule
from torchrl.envs.utils import ExplorationType, set_exploration_type
from torchrl.objectives import ClipPPOLoss

from .apt_loss import tanh_normal_log_prob


class REPAINTLoss(ClipPPOLoss):
    """ClipPPOLoss with REPAINT's kickstarting (representation) and instance-transfer terms.

    Args:
        actor_network: PPO's actor pi_theta.
        critic_network: PPO's value network V_nu.
        source_actor_network: the source policy pi_S (same keys as the actor), never trained.
        zeta: advantage threshold of instance transfer.
        kickstart_coef: beta_0, the initial weight of the cross-entropy toward pi_S.
        kickstart_decay: beta_{k+1} = decay * beta_k at every `next_iteration()`.
        alpha_representation: alpha_1 of the update (the representation transfer's weight).
        alpha_instance: alpha_2 of the update (the instance transfer's weight).
        **ppo_kwargs: `ClipPPOLoss` options (``clip_epsilon``, ``entropy_coeff``, ...).
    """

    def __init__(
        self,
        actor_network: ProbabilisticTensorDictSequential,
        critic_network: TensorDictModule,
        source_actor_network: ProbabilisticTensorDictSequential,
        *,
        zeta: float = 0.0,
        kickstart_coef: float = 1.0,
        kickstart_decay: float = 0.9,
        alpha_representation: float = 1.0,
        alpha_instance: float = 1.0,
        **ppo_kwargs: Any,
    ) -> None:
        if not 0 <= kickstart_decay <= 1:
            raise ValueError(f"kickstart_decay must be in [0, 1], got {kickstart_decay}.")
        super().__init__(actor_network, critic_network, **ppo_kwargs)
        self.convert_to_functional(source_actor_network, "source_actor_network")
        self.source_actor_network_params.requires_grad_(False)
        self.zeta = zeta
        self.kickstart_coef = kickstart_coef
        self.kickstart_decay = kickstart_decay
        self.alpha_representation = alpha_representation
        self.alpha_instance = alpha_instance

    def next_iteration(self) -> float:
        """Decay beta_k after an iteration; returns the new weight."""
        self.kickstart_coef *= self.kickstart_decay
        return self.kickstart_coef

    def _source_dist(self, tensordict: TensorDictBase):
        with (
            torch.no_grad(),
            self.source_actor_network_params.to_module(
                self.source_actor_network, preserve_module_state=False
            ),
        ):
            return self.source_actor_network.get_dist(tensordict)

    def _actor_dist(self, tensordict: TensorDictBase):
        with self.actor_network_params.to_module(self.actor_network, preserve_module_state=False):
            return self.actor_network.get_dist(tensordict)

    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        """L_rep on the target's on-policy batch: PPO's losses and `loss_kickstart`."""
        out = super().forward(tensordict)
        with set_exploration_type(ExplorationType.RANDOM):
            source_action = self._source_dist(tensordict).sample()
        cross_entropy = -tanh_normal_log_prob(self._actor_dist(tensordict), source_action)
        out.set("loss_objective", self.alpha_representation * out.get("loss_objective"))
        out.set(
            "loss_kickstart", self.alpha_representation * self.kickstart_coef * cross_entropy.mean()
        )
        out.set("kickstart_coef", torch.tensor(self.kickstart_coef))
        return out

    def filter_instances(self, tensordict: TensorDictBase) -> TensorDictBase:
        """The source-collected transitions whose advantage is at least `zeta`."""
        advantage = tensordict.get(self.tensor_keys.advantage)
        return tensordict[advantage.reshape(tensordict.shape) >= self.zeta]

    def instance_loss(self, tensordict: TensorDictBase) -> TensorDictBase:
        """L_ins on a source-collected batch with advantages: `loss_instance` and `kept_fraction`.

        The ratio is pi_theta / pi_S: the batch's stored log-prob is replaced by log pi_S(a|s)
        before PPO's clipped objective is computed on the kept transitions.
        """
        kept = self.filter_instances(tensordict)
        n_kept = kept.batch_size.numel()  # TensorDict.numel() reports 1 for an empty batch
        fraction = torch.tensor(n_kept / max(tensordict.batch_size.numel(), 1))
        if n_kept == 0:
            zero = sum(p.sum() * 0 for p in self.actor_network_params.values(True, True))
            return TensorDict({"loss_instance": zero, "kept_fraction": fraction}, [])
        kept = kept.clone(False)
        action = kept.get(self.tensor_keys.action)
        source_log_prob = tanh_normal_log_prob(self._source_dist(kept), action)
        kept.set(self.tensor_keys.sample_log_prob, source_log_prob.detach())
        loss = super().forward(kept).get("loss_objective")
        return TensorDict(
            {"loss_instance": self.alpha_instance * loss, "kept_fraction": fraction}, []
        )
