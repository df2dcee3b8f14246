"""Decoupled encoder-decoder models of a task's dynamics f_P(s, a) -> s' and reward f_R(s, a) -> r.

Paper Section `sec:task_sim`: an encoder maps (s, a) to a latent vector and a decoder predicts
the next state or the reward; dynamics and reward get separate models, trained with MSE and
Adam. As is standard, inputs are normalised with the training data's mean and std, the dynamics
model predicts the normalised change s' - s, and training stops early on a held-out split.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import torch
from torch import nn

from ...device import resolve_device


@dataclass(frozen=True)
class Transitions:
    """Batched (s, a, r, s') of one task."""

    observation: torch.Tensor
    action: torch.Tensor
    reward: torch.Tensor  # [N]
    next_observation: torch.Tensor

    def __len__(self) -> int:
        return len(self.reward)

    def subset(self, index: torch.Tensor) -> Transitions:
        return Transitions(
            self.observation[index],
            self.action[index],
            self.reward[index],
            self.next_observation[index],
        )

    def split(self, fractions: tuple[float, ...], seed: int) -> list[Transitions]:
        """Random disjoint subsets with the given fractions (the last takes the rest)."""
        order = torch.randperm(len(self), generator=torch.Generator().manual_seed(seed))
        sizes = [int(f * len(self)) for f in fractions[:-1]]
        bounds = torch.tensor([0, *sizes]).cumsum(0).tolist() + [len(self)]
        return [self.subset(order[a:b]) for a, b in zip(bounds[:-1], bounds[1:], strict=True)]


class EncoderDecoder(nn.Module):
    """(s, a) -> latent -> output, with input and output normalisation built in."""

    def __init__(self, in_features: int, out_features: int, hidden: int = 200, latent: int = 64):
        super().__init__()
        self.encoder = nn.Sequential(
            nn.Linear(in_features, hidden), nn.ReLU(), nn.Linear(hidden, latent), nn.ReLU()
        )
        self.decoder = nn.Sequential(
            nn.Linear(latent, hidden), nn.ReLU(), nn.Linear(hidden, out_features)
        )
        self.register_buffer("in_mean", torch.zeros(in_features))
        self.register_buffer("in_std", torch.ones(in_features))
        self.register_buffer("out_mean", torch.zeros(out_features))
        self.register_buffer("out_std", torch.ones(out_features))

    def fit_normalisation(self, inputs: torch.Tensor, targets: torch.Tensor) -> None:
        self.in_mean.copy_(inputs.mean(0))
        self.in_std.copy_(inputs.std(0).clamp_min(1e-6))
        self.out_mean.copy_(targets.mean(0))
        self.out_std.copy_(targets.std(0).clamp_min(1e-6))

    def normalised(self, inputs: torch.Tensor) -> torch.Tensor:
        return self.decoder(self.encoder((inputs - self.in_mean) / self.in_std))

    def forward(self, inputs: torch.Tensor) -> torch.Tensor:
        return self.normalised(inputs) * self.out_std + self.out_mean


class DynamicsModel(nn.Module):
    """f_P(s, a) = s + Delta(s, a)."""

    def __init__(self, obs_size: int, action_size: int, **sizes):
        super().__init__()
        self.net = EncoderDecoder(obs_size + action_size, obs_size, **sizes)

    @staticmethod
    def io(data: Transitions) -> tuple[torch.Tensor, torch.Tensor]:
        inputs = torch.cat([data.observation, data.action], -1)
        return inputs, data.next_observation - data.observation

    def predict(self, data: Transitions) -> torch.Tensor:
        return data.observation + self.net(self.io(data)[0])

    @staticmethod
    def truth(data: Transitions) -> torch.Tensor:
        return data.next_observation


class RewardModel(nn.Module):
    """f_R(s, a) = r."""

    def __init__(self, obs_size: int, action_size: int, **sizes):
        super().__init__()
        self.net = EncoderDecoder(obs_size + action_size, 1, **sizes)

    @staticmethod
    def io(data: Transitions) -> tuple[torch.Tensor, torch.Tensor]:
        return torch.cat([data.observation, data.action], -1), data.reward.unsqueeze(-1)

    def predict(self, data: Transitions) -> torch.Tensor:
        return self.net(self.io(data)[0])

    @staticmethod
    def truth(data: Transitions) -> torch.Tensor:
        return data.reward.unsqueeze(-1)


def prediction_errors(model: DynamicsModel | RewardModel, data: Transitions) -> torch.Tensor:
    """xi_k = ||f(s_k, a_k) - truth_k||_2 for each transition."""
    with torch.no_grad():
        return (model.predict(data) - model.truth(data)).norm(dim=-1)


@dataclass(frozen=True)
class TrainConfig:
    epochs: int = 100
    batch_size: int = 256
    lr: float = 1e-3
    patience: int = 5  # epochs without a better held-out loss before stopping
    seed: int = 0
    device: str = "cpu"  # cpu | cuda | auto: where the models train (they are returned on cpu)


def train_model(
    model: DynamicsModel | RewardModel,
    train: Transitions,
    valid: Transitions,
    config: TrainConfig = TrainConfig(),
) -> DynamicsModel | RewardModel:
    """MSE on normalised targets with Adam; returns the model at its best held-out loss."""
    torch.manual_seed(config.seed)
    device = resolve_device(config.device)
    model.to(device)
    inputs, targets = (t.to(device) for t in model.io(train))
    valid_inputs, valid_targets = (t.to(device) for t in model.io(valid))
    model.net.fit_normalisation(inputs, targets)
    norm = model.net
    scaled = (targets - norm.out_mean) / norm.out_std
    valid_scaled = (valid_targets - norm.out_mean) / norm.out_std
    optimizer = torch.optim.Adam(model.parameters(), lr=config.lr)
    best, best_state, stale = float("inf"), copy.deepcopy(model.state_dict()), 0
    for _ in range(config.epochs):
        for batch in torch.randperm(len(inputs), device=device).split(config.batch_size):
            loss = nn.functional.mse_loss(norm.normalised(inputs[batch]), scaled[batch])
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
        with torch.no_grad():
            valid_loss = nn.functional.mse_loss(norm.normalised(valid_inputs), valid_scaled).item()
        if valid_loss < best - 1e-6:
            best, best_state, stale = valid_loss, copy.deepcopy(model.state_dict()), 0
        else:
            stale += 1
            if stale >= config.patience:
                break
    model.load_state_dict(best_state)
    return model.to("cpu")
