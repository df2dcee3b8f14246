"""Update throughput of torchrl's SACLoss against APTLoss, interleaved in one process.

    python benchmarks/update.py --threads 1 --rounds 7 --steps 100

Settings: (a) 256x2 hidden, batch 256; (b) the paper's 200x4, batch 64. One update is the
loss forward, backward, an Adam step and a SoftUpdate of the target critic; obs 17, action 6
(HalfCheetah). Variants alternate round by round so that load drifts hit them alike; the table
gives median updates/s and the ratio of each to SACLoss.
"""

from __future__ import annotations

import argparse
import statistics
import time
import warnings

import torch
from tensordict import TensorDict
from torchrl.data import Bounded
from torchrl.objectives import SACLoss, SoftUpdate

from aptrl_torchrl.models import make_actor, make_critic
from aptrl_torchrl.objectives import APTLoss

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


def make_update(name: str, hidden: tuple[int, ...]):
    spec = Bounded(-1.0, 1.0, shape=(ACT,))
    actor, critic = make_actor(OBS, spec, hidden), make_critic(OBS, ACT, hidden)
    if name == "SACLoss":
        loss = SACLoss(actor, critic, action_spec=spec)
    else:
        loss = APTLoss(actor, critic, make_actor(OBS, spec, hidden), action_spec=spec)
    loss.make_value_estimator(gamma=0.99)
    updater = SoftUpdate(loss, tau=0.005)
    optimizer = torch.optim.Adam(loss.parameters(), lr=3e-4)

    def update(batch: TensorDict) -> None:
        out = loss(batch)
        sum(v for k, v in out.items() if k.startswith("loss_")).backward()
        optimizer.step()
        optimizer.zero_grad(set_to_none=True)
        updater.step()

    return update


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--steps", type=int, default=100, help="updates per round and variant")
    parser.add_argument("--settings", default="ab")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    warnings.filterwarnings("ignore")
    variants = ("SACLoss", "APTLoss")
    print(f"threads={args.threads} rounds={args.rounds} steps/round={args.steps}")
    print(f"{'setting':<8}{'variant':<10}{'updates/s':>10}{'vs SACLoss':>12}")
    for setting in args.settings:
        hidden, batch_size = SETTINGS[setting]
        batch = make_batch(batch_size)
        updates = {name: make_update(name, hidden) for name in variants}
        for update in updates.values():  # warm-up
            for _ in range(10):
                update(batch)
        rates: dict[str, list[float]] = {name: [] for name in variants}
        for _ in range(args.rounds):
            for name, update in updates.items():
                start = time.perf_counter()
                for _ in range(args.steps):
                    update(batch)
                rates[name].append(args.steps / (time.perf_counter() - start))
        base = statistics.median(rates["SACLoss"])
        for name in variants:
            rate = statistics.median(rates[name])
            print(f"({setting}){'':<5}{name:<10}{rate:>10.1f}{rate / base:>11.2f}x")


if __name__ == "__main__":
    main()
