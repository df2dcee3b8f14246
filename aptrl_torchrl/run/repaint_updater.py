"""REPAINT as an updater of the `Driver`: one iteration of Algorithm `alg:repaint` per batch.

For each run, every collected target batch S is one iteration k:
1. GAE advantages for S with the current value network; S fills the run's buffer (sampled
   without replacement);
2. a batch S~ of the same size collected with the source policy, its advantages from the same
   value network, the transitions with advantage >= zeta kept (`REPAINTLoss.filter_instances`);
3. `epochs` passes of PPO minibatches of S, each with `loss_instance` on a minibatch of the
   kept S~, gradient norm clipped;
4. the kickstarting weight beta_k decays.

S~ is collected in the target task too, so its frames count towards the run's frames: at equal
frames REPAINT has used as many target-task interactions as the off-policy runs.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer
from torchrl.data.replay_buffers.samplers import SamplerWithoutReplacement
from torchrl.envs import EnvBase
from torchrl.envs.utils import ExplorationType, set_exploration_type
from torchrl.objectives.value import GAE

from ..device import resolve_device
from ..tasks import make_env
from .resume import env_state, set_env_state
from .run import Run
from .streams import stream_seed


@dataclass(frozen=True)
class PPOSettings:
    """PPO's iteration: epochs over the batch, GAE's gamma and lambda, gradient-norm clip."""

    epochs: int = 10
    gamma: float = 0.99
    lmbda: float = 0.95
    max_grad_norm: float = 0.5


def minibatch_buffer(size: int, batch_size: int, device: str = "cpu") -> TensorDictReplayBuffer:
    """A buffer of one iteration's transitions, sampled in minibatches without replacement."""
    return TensorDictReplayBuffer(
        storage=LazyTensorStorage(size, device=resolve_device(device)),
        sampler=SamplerWithoutReplacement(),
        batch_size=batch_size,
    )


def scalar_keys(tensordict: TensorDictBase) -> list[str]:
    return [key for key, value in tensordict.items() if value.numel() == 1]


class SourceCollector:
    """The source policy's batches S~ in its own copy of the target task (stochastic actions);
    its state (the env's mid-episode state and current tensordict) resumes exactly."""

    def __init__(self, env: EnvBase, policy: torch.nn.Module, device: torch.device) -> None:
        self.env, self.policy, self.device = env, policy.to(device), device
        self._state: TensorDictBase | None = None

    @torch.no_grad()
    def collect(self, frames: int) -> TensorDictBase:
        if self._state is None:
            self._state = self.env.reset()
        steps = []
        with set_exploration_type(ExplorationType.RANDOM):
            for _ in range(frames):
                action = self.policy(self._state.to(self.device))["action"].cpu()
                self._state["action"] = action
                transition, self._state = self.env.step_and_maybe_reset(self._state)
                steps.append(transition)
        return torch.stack(steps).to(self.device)

    def state_dict(self) -> dict:
        current = None if self._state is None else self._state.to_dict()
        return {"env": env_state(self.env), "state": current}

    def load_state_dict(self, state: dict) -> None:
        self.env.reset()
        set_env_state(self.env, state["env"])
        if state["state"] is not None:
            self._state = TensorDict(state["state"], batch_size=[])


class REPAINTUpdater:
    """REPAINT for `runs` (each a `REPAINTLoss` run whose `buffer` is a `minibatch_buffer`),
    each with the source actor of `sources` collecting in its own copy of the target task."""

    def __init__(self, runs: Sequence[Run], sources: Sequence, ppo: PPOSettings) -> None:
        self.runs, self.ppo = list(runs), ppo
        settings = runs[0].settings
        frames = settings.collect.frames_per_batch
        minibatch = settings.optim.batch_size
        self.minibatches = frames // minibatch
        self.updates_per_batch = ppo.epochs * self.minibatches
        self.first_update = 0
        self.advantages = [
            GAE(gamma=ppo.gamma, lmbda=ppo.lmbda, value_network=run.loss.critic_network)
            for run in self.runs
        ]
        self.source_batches = [
            SourceCollector(
                make_env(run.settings.task, seed=stream_seed(run.seed, "source_env")),
                source,
                run.device,
            )
            for run, source in zip(self.runs, sources, strict=True)
        ]
        self.instances = [minibatch_buffer(frames, minibatch, run.device) for run in self.runs]
        self.optimizers = [
            torch.optim.Adam(
                [p for p in run.loss.parameters() if p.requires_grad], settings.optim.lr
            )
            for run in self.runs
        ]
        self._batch: TensorDictBase | None = None

    def act(self, tensordict: TensorDictBase) -> TensorDictBase:
        """Each run's actor (with its behaviour log-prob, which PPO's ratio needs)."""
        out = []
        with torch.no_grad(), set_exploration_type(ExplorationType.RANDOM):
            for run, td in zip(self.runs, tensordict.unbind(0), strict=True):
                with run.rng.active():
                    out.append(run.actor(td.to(run.device)).cpu())
        return torch.stack(out)

    def ends_episodes(self) -> bool:
        return False  # episodes end only where the env ends them

    def observe(self, batch: TensorDictBase) -> None:
        self._batch = batch.to(self.runs[0].device)

    def update(self, safe_point: Callable[[], None] = lambda: None) -> list[TensorDictBase]:
        return [
            self._iteration(k, run, batch, safe_point)
            for k, (run, batch) in enumerate(zip(self.runs, self._batch.unbind(0), strict=True))
        ]

    def _iteration(
        self, k: int, run: Run, batch: TensorDictBase, safe_point: Callable[[], None]
    ) -> TensorDictBase:
        loss, advantage = run.loss, self.advantages[k]
        transfer_instances = loss.alpha_instance != 0  # 0: no source samples (PPO's own run)
        with torch.no_grad(), run.rng.active():
            advantage(batch)
            if transfer_instances:
                source = self.source_batches[k].collect(batch.shape[0])
                advantage(source)
        run.buffer.empty()
        run.buffer.extend(batch.reshape(-1))
        instances = self.instances[k]
        instances.empty()
        kept_fraction = 0.0
        if transfer_instances:
            run.frames += source.numel()
            source = source.reshape(-1)
            kept = loss.filter_instances(source)
            if kept.batch_size.numel():
                instances.extend(kept)
            kept_fraction = kept.batch_size.numel() / source.batch_size.numel()
        total = None
        with run.rng.active():
            for _ in range(self.updates_per_batch):
                safe_point()
                losses = loss(run.buffer.sample())
                if len(instances):
                    losses.set(
                        "loss_instance", loss.instance_loss(instances.sample())["loss_instance"]
                    )
                objective = sum(v for key, v in losses.items() if key.startswith("loss_"))
                self.optimizers[k].zero_grad(set_to_none=True)
                objective.backward()
                torch.nn.utils.clip_grad_norm_(
                    [p for g in self.optimizers[k].param_groups for p in g["params"]],
                    self.ppo.max_grad_norm,
                )
                self.optimizers[k].step()
                losses = losses.detach().select(*scalar_keys(losses))
                total = losses if total is None else total + losses
        total = total / self.updates_per_batch
        total.set("kept_fraction", torch.tensor(kept_fraction))
        loss.next_iteration()
        return total

    def sync(self) -> None:
        pass

    def state_dict(self) -> dict:
        return {
            "optimizers": [optimizer.state_dict() for optimizer in self.optimizers],
            "kickstart_coefs": [run.loss.kickstart_coef for run in self.runs],
            "sources": [source.state_dict() for source in self.source_batches],
        }

    def load_state_dict(self, state: dict) -> None:
        for optimizer, saved in zip(self.optimizers, state["optimizers"], strict=True):
            optimizer.load_state_dict(saved)
        for run, coef in zip(self.runs, state["kickstart_coefs"], strict=True):
            run.loss.kickstart_coef = coef
        for source, saved in zip(self.source_batches, state["sources"], strict=True):
            source.load_state_dict(saved)
