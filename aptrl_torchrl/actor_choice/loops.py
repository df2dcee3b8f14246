"""An `ActorChoice` in loops other than the project's `Driver`.

* `ChosenActor`: the collector's policy. At every frame it asks the choice who acts and
  writes that actor's action (the target actor pi_phi, a source mu_psi, or uniform random
  actions in the warm-up), so that `torchrl.collectors.Collector(env, ChosenActor(...))`
  collects as a `Run` does. One env (a batch of one frame per step).
* `ActorChoiceHook`: the choice on a `torchrl.trainers.Trainer` whose collector's policy is a
  `ChosenActor`: every collected batch is observed (``batch_process``), the mean loss
  outputs of each batch's optimisation steps reach `ActorChoice.updated`
  (``post_optim_complete_log``), and the choice's state is saved with the Trainer's
  (`register_module`).

`ChosenActor.deployed_actor` is the policy to hand over, whoever the loop is.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import torch
from tensordict import TensorDictBase
from tensordict.nn import TensorDictModuleBase
from torchrl.data import Composite, TensorSpec, Unbounded
from torchrl.trainers import Trainer, TrainerHookBase

from .choices import ActorChoice
from .names import source_index


class ChosenActor(TensorDictModuleBase):
    """Acts with the actor `choice` names at each frame (module docstring).

    Args:
        choice: the run's `ActorChoice`.
        target: the target actor pi_phi (a torchrl actor writing ``action``).
        sources: the source actors mu_psi, in the choice's order.
        action_spec: the env's action spec, for the warm-up's random actions.
    """

    def __init__(
        self,
        choice: ActorChoice,
        target: torch.nn.Module,
        sources: Sequence[torch.nn.Module],
        action_spec: TensorSpec,
    ) -> None:
        super().__init__()
        if len(sources) != choice.sources:
            raise ValueError(
                f"the choice has {choice.sources} sources, ChosenActor got {len(sources)}."
            )
        self.in_keys, self.out_keys = ["observation", "is_init"], ["action", "acting"]
        # with every output in a spec, a collector never probes the policy (a probe would be
        # a frame the choice counted): `acting` is the frame's actor, -1 for random actions,
        # 0 for the target actor, i + 1 for source i
        acting = Unbounded(shape=(*action_spec.shape[:-1], 1), dtype=torch.long)
        self.spec = Composite(action=action_spec, acting=acting, shape=action_spec.shape[:-1])
        self.choice, self.target = choice, target
        self.sources = torch.nn.ModuleList(sources)
        self.action_spec = action_spec
        self.frames = 0  # frames acted

    def actor(self, name: str) -> torch.nn.Module | None:
        """The module of actor `name` (None for random actions)."""
        if name == "target":
            return self.target
        i = source_index(name)
        return None if i is None else self.sources[i]

    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        if tensordict.numel() != 1:
            raise ValueError(
                f"ChosenActor acts in one env (a batch of one frame), got {tensordict.shape}."
            )
        start = tensordict.get("is_init", None)
        name = self.choice.act(self.frames, start is None or bool(start.any()))
        self.frames += 1
        actor, index = self.actor(name), source_index(name)
        code = 0 if name == "target" else (-1 if index is None else index + 1)
        tensordict["acting"] = torch.full((*tensordict.shape, 1), code, dtype=torch.long)
        if actor is None:
            tensordict["action"] = self.action_spec.rand(tensordict.shape)
            return tensordict
        return actor(tensordict)

    def deployed_actor(self) -> torch.nn.Module:
        """The actor handed to the user now (`ActorChoice.deployed`)."""
        return self.actor(self.choice.deployed())

    def state_dict_for_resume(self) -> dict[str, Any]:
        return {"frames": self.frames, "choice": self.choice.state_dict()}

    def load_state_for_resume(self, state: dict[str, Any]) -> None:
        self.frames = state["frames"]
        self.choice.load_state_dict(state["choice"])


class ActorChoiceHook(TrainerHookBase):
    """A `ChosenActor`'s choice on a torchrl `Trainer` (module docstring)."""

    def __init__(self, policy: ChosenActor) -> None:
        self.policy = policy

    def observe(self, batch: TensorDictBase) -> TensorDictBase:
        self.policy.choice.observe(batch.reshape(-1))
        return batch

    def updated(self, optim_steps, losses):  # no hints: torchrl checks those it finds
        """After a batch's optimisation steps: their count in all and mean loss outputs."""
        if losses is not None:
            self.policy.choice.updated(optim_steps, losses)

    def state_dict(self) -> dict[str, Any]:
        return self.policy.state_dict_for_resume()

    def load_state_dict(self, state_dict: dict[str, Any]) -> None:
        self.policy.load_state_for_resume(state_dict)

    def register(self, trainer: Trainer, name: str = "actor_choice") -> None:
        trainer.register_op("batch_process", self.observe)
        trainer.register_op("post_optim_complete_log", self.updated)
        trainer.register_module(name, self)
