"""`EpisodeLedger`: the returns of training episodes by the actor that played them."""

from __future__ import annotations

import math

import pytest
import torch
from tensordict import TensorDict

from aptrl_torchrl.actor_choice import EpisodeLedger


def frames(starts, dones, totals) -> TensorDict:
    t = len(starts)
    return TensorDict(
        {
            "is_init": torch.tensor(starts).view(t, 1),
            ("next", "done"): torch.tensor(dones).view(t, 1),
            ("next", "episode_reward"): torch.tensor(totals, dtype=torch.float32).view(t, 1),
            ("next", "reward"): torch.zeros(t, 1),
        },
        batch_size=[t],
    )


def test_only_episodes_one_actor_played_throughout_count():
    ledger = EpisodeLedger()
    for actor in ["source", "source", "random", "random", "target", "target"]:
        ledger.acted(actor)
    # episodes: frames 0-1 (source), 2-3 (random), 4-5 (target, still running)
    ledger.observe(frames([1, 0, 1, 0, 1, 0], [0, 1, 0, 1, 0, 0], [1, 3, -1, -2, 5, 6]))
    assert ledger.last_return("source") == 3 and ledger.last_return("random") == -2
    assert math.isnan(ledger.last_return("target"))
    assert ledger.episodes == {"source": 1, "random": 1}  # whole episodes, per step:
    assert (ledger.last_episode_rate("source"), ledger.last_episode_rate("random")) == (1.5, -1)
    ledger.acted("source")  # the running episode changes actor: it counts for none
    ledger.acted("target")
    ledger.observe(frames([0, 0], [0, 1], [7, 9]))
    assert math.isnan(ledger.last_return("target")) and ledger.last_return("source") == 3
    state = ledger.state_dict()
    again = EpisodeLedger()
    again.load_state_dict(state)
    assert again.returns == ledger.returns
    assert (again.episodes, again.episode_rates) == (ledger.episodes, ledger.episode_rates)
    with pytest.raises(ValueError, match="actor must be one of"):
        ledger.acted("teacher")


def test_reward_rates_say_whether_the_source_earns_more():
    """The source against the target actor's last frames, or the random warm-up's before the
    target actor acted; with no evidence, the source."""
    ledger = EpisodeLedger(window=2)
    assert ledger.source_earns_more()
    for actor in ["source", "source", "random", "random"]:
        ledger.acted(actor)
    batch = frames([1, 0, 1, 0], [0, 1, 0, 1], [-5, -10, 0, 0])
    batch["next", "reward"] = torch.tensor([-5.0, -5.0, 0.0, 0.0]).view(4, 1)
    ledger.observe(batch)
    assert ledger.reward_rate("source") == -5 and not ledger.source_earns_more()
    for _ in range(3):
        ledger.acted("target")
    batch = frames([1, 0, 0], [0, 0, 0], [-9, -18, -27])
    batch["next", "reward"] = torch.tensor([-9.0, -9.0, -9.0]).view(3, 1)
    ledger.observe(batch)
    assert ledger.reward_rate("target") == -9 and ledger.source_earns_more()


def test_several_sources_each_have_their_reward_rate():
    """Sources `source`, `source1`: each its own rate and gap; the best by measured rate."""
    ledger = EpisodeLedger(window=4, sources=2)
    assert ledger.actors == ("source", "source1", "target", "random")
    assert ledger.best_source() == 0  # no evidence
    for actor in ["source", "source", "source1", "source1", "random", "random"]:
        ledger.acted(actor)
    batch = frames([1, 0, 1, 0, 1, 0], [0, 1, 0, 1, 0, 1], [-2, -4, 3, 6, 0, 0])
    batch["next", "reward"] = torch.tensor([-2.0, -2.0, 3.0, 3.0, 0.0, 0.0]).view(6, 1)
    ledger.observe(batch)
    assert (ledger.source_rate_gap(0), ledger.source_rate_gap(1)) == (-2.0, 3.0)
    assert ledger.best_source() == 1 and ledger.source_earns_more()
    assert not ledger.source_earns_more(0)
    assert ledger.last_return("source1") == 6
    with pytest.raises(ValueError, match="actor must be one of"):
        ledger.acted("source2")


def test_without_target_or_random_frames_each_source_is_measured_against_the_best_other():
    """A warm-up the sources played throughout leaves the return guard no target actor's or
    random frames to measure against: each source then against the best other source (one
    source: no evidence, +inf); the target actor's frames replace that reference."""
    ledger = EpisodeLedger(window=4, sources=3)
    for actor in ["source", "source", "source1", "source1"]:
        ledger.acted(actor)
    batch = frames([1, 0, 1, 0], [0, 1, 0, 1], [-14, -28, 14, 28])
    batch["next", "reward"] = torch.tensor([-14.0, -14.0, 14.0, 14.0]).view(4, 1)
    ledger.observe(batch)
    assert (ledger.source_rate_gap(0), ledger.source_rate_gap(1)) == (-28.0, 28.0)
    assert ledger.source_rate_gap(2) == math.inf  # source 2 has not acted
    assert ledger.best_source() == 1 and ledger.source_earns_more()
    ledger.acted("target")
    batch = frames([1], [0], [2])
    batch["next", "reward"] = torch.tensor([2.0]).view(1, 1)
    ledger.observe(batch)
    assert (ledger.source_rate_gap(0), ledger.source_rate_gap(1)) == (-16.0, 12.0)
    alone = EpisodeLedger(window=4)
    alone.acted("source")
    alone.observe(frames([1], [0], [-14]))
    assert alone.source_rate_gap() == math.inf
