"""Update throughput of torchrl's SACLoss, APTLoss, the fast path and a plain-PyTorch SAC.

    python benchmarks/update.py --threads 1 --rounds 7 --steps 100
    python benchmarks/update.py --threads 2 --ensemble 1,2,4,8    # K runs in one ensemble
    python benchmarks/update.py --threads 1 --orders 5            # update_order, K=5 runs
    python benchmarks/update.py --threads 2 --compile 1,5         # torch.compile, K=1 and K=5

"FusedAPT" is the trainers' fast path (`aptrl_torchrl.run.fused_update.FusedUpdate`, `fast=true`)
on one run; with `--ensemble`, K APT runs share one `FusedUpdate` and the table gives the total
updates/s (K updates per step) against K=1.

"PlainSAC" is a CleanRL-style SAC update written here in plain PyTorch as the reference: twin
critic and actor MLPs of the same sizes, one Adam each, auto-tuned temperature, a foreach
Polyak update of the target critics.

Settings: (a) 256x2 hidden, batch 256; (b) the paper's 200x4, batch 64. One update is the
loss forward, backward, an Adam step and a SoftUpdate of the target critic; obs 17, action 6
(HalfCheetah). Variants alternate round by round so that load drifts hit them alike; the table
gives median updates/s and the ratio of each to SACLoss and to PlainSAC.
"""

from __future__ import annotations

import argparse
import copy
import statistics
import time
import warnings

import torch
from tensordict import TensorDict
from torch import nn
from torchrl.data import Bounded
from torchrl.objectives import SACLoss, SoftUpdate

from aptrl_torchrl.models import make_actor, make_critic
from aptrl_torchrl.objectives import APTLoss
from aptrl_torchrl.run.fused_update import FusedUpdate

OBS, ACT = 17, 6
SETTINGS = {"a": ((256, 256), 256), "b": ((200, 200, 200, 200), 64)}


def make_batch(batch: int) -> TensorDict:
    return TensorDict(
        {
            "observation": torch.randn(batch, OBS),
            "action": torch.rand(batch, ACT) * 2 - 1,
            "next": {
                "observation": torch.randn(batch, OBS),
                "reward": torch.randn(batch, 1),
                "done": torch.zeros(batch, 1, dtype=torch.bool),
                "terminated": torch.zeros(batch, 1, dtype=torch.bool),
            },
        },
        [batch],
    )


def mlp(sizes: list[int]) -> nn.Sequential:
    layers: list[nn.Module] = []
    for i, (a, b) in enumerate(zip(sizes[:-1], sizes[1:], strict=True)):
        layers.append(nn.Linear(a, b))
        if i < len(sizes) - 2:
            layers.append(nn.ReLU())
    return nn.Sequential(*layers)


def make_plain_sac_update(hidden: tuple[int, ...]):
    """A CleanRL-style SAC update on tensors (no TensorDict), as the speed reference."""
    actor = mlp([OBS, *hidden, 2 * ACT])
    critics = nn.ModuleList([mlp([OBS + ACT, *hidden, 1]) for _ in range(2)])
    targets = copy.deepcopy(critics).requires_grad_(False)
    log_alpha = torch.zeros((), requires_grad=True)
    actor_opt = torch.optim.Adam(actor.parameters(), lr=3e-4)
    critic_opt = torch.optim.Adam(critics.parameters(), lr=3e-4)
    alpha_opt = torch.optim.Adam([log_alpha], lr=3e-4)
    online, target = list(critics.parameters()), list(targets.parameters())

    def sample(obs):
        mean, log_std = actor(obs).chunk(2, -1)
        std = log_std.clamp(-5, 2).exp()
        u = mean + std * torch.randn_like(mean)
        a = torch.tanh(u)
        log_prob = (
            torch.distributions.Normal(mean, std).log_prob(u) - torch.log1p(-a.pow(2) + 1e-6)
        ).sum(-1)
        return a, log_prob

    def q(nets, obs, act):
        x = torch.cat([obs, act], -1)
        return torch.stack([net(x).squeeze(-1) for net in nets])

    def update(batch: TensorDict) -> None:
        obs, act = batch["observation"], batch["action"]
        reward = batch["next", "reward"].squeeze(-1)
        done = batch["next", "terminated"].squeeze(-1).float()
        alpha = log_alpha.exp().detach()
        with torch.no_grad():
            next_a, next_lp = sample(batch["next", "observation"])
            next_q = q(targets, batch["next", "observation"], next_a).min(0).values
            y = reward + 0.99 * (1 - done) * (next_q - alpha * next_lp)
        critic_loss = (q(critics, obs, act) - y).pow(2).mean(-1).sum()
        critic_opt.zero_grad(set_to_none=True)
        critic_loss.backward()
        critic_opt.step()
        a, lp = sample(obs)
        actor_loss = (alpha * lp - q(critics, obs, a).min(0).values).mean()
        actor_opt.zero_grad(set_to_none=True)
        actor_loss.backward()
        actor_opt.step()
        alpha_loss = -(log_alpha * (lp.detach() - ACT)).mean()
        alpha_opt.zero_grad(set_to_none=True)
        alpha_loss.backward()
        alpha_opt.step()
        with torch.no_grad():
            torch._foreach_lerp_(target, online, 0.005)

    return update


def make_loss(name: str, hidden: tuple[int, ...], **apt_options) -> SACLoss:
    spec = Bounded(-1.0, 1.0, shape=(ACT,))
    actor, critic = make_actor(OBS, spec, hidden), make_critic(OBS, ACT, hidden)
    options = {"action_spec": spec, "loss_function": "l2", "delay_qvalue": True}
    if name == "SACLoss":
        loss = SACLoss(actor, critic, **options)
    else:
        source, source_critic = make_actor(OBS, spec, hidden), make_critic(OBS, ACT, hidden)
        loss = APTLoss(
            actor, critic, source, source_qvalue_network=source_critic, **apt_options, **options
        )
    loss.make_value_estimator(gamma=0.99)
    return loss


def make_fused_update(
    hidden: tuple[int, ...],
    runs: int = 1,
    update_order: str = "parallel",
    compile: bool = False,
    device: str = "cpu",
):
    losses = [make_loss("APTLoss", hidden, update_order=update_order) for _ in range(runs)]
    fused = FusedUpdate(losses, lr=3e-4, alpha_lr=3e-4).to(device)
    if compile:
        fused.compile_terms()

    def update(batch: TensorDict) -> None:
        fused.step(batch.expand(runs, *batch.shape))

    return update


def make_update(name: str, hidden: tuple[int, ...]):
    if name == "PlainSAC":
        return make_plain_sac_update(hidden)
    if name == "FusedAPT":
        return make_fused_update(hidden)
    loss = make_loss(name, hidden)
    updater = SoftUpdate(loss, tau=0.005)
    optimizer = torch.optim.Adam(loss.parameters(), lr=3e-4)

    def update(batch: TensorDict) -> None:
        out = loss(batch)
        sum(v for k, v in out.items() if k.startswith("loss_")).backward()
        optimizer.step()
        optimizer.zero_grad(set_to_none=True)
        updater.step()

    return update


def interleaved_rates(updates: dict, batch: TensorDict, rounds: int, steps: int) -> dict:
    """Median updates/s of each variant, variants alternating round by round."""
    for update in updates.values():  # warm-up
        for _ in range(10):
            update(batch)
    rates: dict[str, list[float]] = {name: [] for name in updates}
    for _ in range(rounds):
        for name, update in updates.items():
            start = time.perf_counter()
            for _ in range(steps):
                update(batch)
            rates[name].append(steps / (time.perf_counter() - start))
    return {name: statistics.median(r) for name, r in rates.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--steps", type=int, default=100, help="updates per round and variant")
    parser.add_argument("--settings", default="ab")
    parser.add_argument("--ensemble", default="", help="comma-separated K, e.g. 1,2,4,8")
    parser.add_argument("--orders", type=int, default=0, help="K runs: parallel vs sequential")
    parser.add_argument("--compile", default="", help="comma-separated K: eager vs compiled")
    parser.add_argument("--device", default="cpu", help="cpu | cuda (with --compile)")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    warnings.filterwarnings("ignore")
    print(f"threads={args.threads} rounds={args.rounds} steps/round={args.steps}")
    if args.ensemble:
        ensemble_table(args, [int(k) for k in args.ensemble.split(",")])
        return
    if args.orders:
        orders_table(args, args.orders)
        return
    if args.compile:
        compile_table(args, [int(k) for k in args.compile.split(",")])
        return
    variants = ("SACLoss", "APTLoss", "FusedAPT", "PlainSAC")
    print(f"{'setting':<8}{'variant':<10}{'updates/s':>10}{'vs SACLoss':>12}{'vs PlainSAC':>13}")
    for setting in args.settings:
        hidden, batch_size = SETTINGS[setting]
        updates = {name: make_update(name, hidden) for name in variants}
        rates = interleaved_rates(updates, make_batch(batch_size), args.rounds, args.steps)
        for name, rate in rates.items():
            print(
                f"({setting}){'':<5}{name:<10}{rate:>10.1f}{rate / rates['SACLoss']:>11.2f}x"
                f"{rate / rates['PlainSAC']:>12.2f}x"
            )


def ensemble_table(args, ks: list[int]) -> None:
    """Total APT updates/s of K runs in one `FusedUpdate` against one run (K=1)."""
    print(f"{'setting':<8}{'K':>3}{'steps/s':>10}{'updates/s':>11}{'vs K=1':>9}")
    for setting in args.settings:
        hidden, batch_size = SETTINGS[setting]
        updates = {k: make_fused_update(hidden, k) for k in ks}
        rates = interleaved_rates(updates, make_batch(batch_size), args.rounds, args.steps)
        base = rates[ks[0]] * ks[0]
        for k, rate in rates.items():
            print(f"({setting}){'':<5}{k:>3}{rate:>10.1f}{rate * k:>11.1f}{rate * k / base:>8.2f}x")


def orders_table(args, k: int) -> None:
    """K fused APT runs' steps/s under `update_order="sequential"` (one Adam step per stage,
    the authors' order) against ``"parallel"`` (one step)."""
    print(f"{'setting':<8}{'order':<12}{'steps/s':>10}{'vs parallel':>13}")
    for setting in args.settings:
        hidden, batch_size = SETTINGS[setting]
        updates = {
            order: make_fused_update(hidden, k, order) for order in ("parallel", "sequential")
        }
        rates = interleaved_rates(updates, make_batch(batch_size), args.rounds, args.steps)
        for order, rate in rates.items():
            print(f"({setting}){'':<5}{order:<12}{rate:>10.1f}{rate / rates['parallel']:>12.2f}x")


def compile_table(args, ks: list[int]) -> None:
    """K fused APT runs' steps/s with `FusedUpdate.compile_terms` (inductor) against the eager
    fused step, interleaved; the compile's cost up front and the step at which it pays."""
    print(
        f"{'setting':<8}{'K':>3}{'eager':>9}{'compiled':>10}{'ratio':>8}{'compile s':>11}"
        f"{'pays after':>12}"
    )
    for setting in args.settings:
        hidden, batch_size = SETTINGS[setting]
        batch = make_batch(batch_size).to(args.device)
        for k in ks:
            updates = {"eager": make_fused_update(hidden, k, device=args.device)}
            compiled = make_fused_update(hidden, k, compile=True, device=args.device)
            start = time.perf_counter()
            for _ in range(2):  # the eager first step (it counts the draws), then the compile
                compiled(batch)
            compile_s = time.perf_counter() - start
            updates["compiled"] = compiled
            rates = interleaved_rates(updates, batch, args.rounds, args.steps)
            eager, fast = rates["eager"], rates["compiled"]
            saved = 1 / eager - 1 / fast  # seconds saved per step
            pays = f"{compile_s / saved:>11.0f}" if saved > 0 else f"{'never':>11}"
            print(
                f"({setting}){'':<5}{k:>3}{eager:>9.1f}{fast:>10.1f}{fast / eager:>7.2f}x"
                f"{compile_s:>11.1f} {pays}"
            )


if __name__ == "__main__":
    main()
