"""`actor_choice`: the evidence the choice keeps, its rules' decisions on known evidence, its
state across a resume, and the component in a plain torchrl `Trainer` (`ActorChoiceHook`)."""

from __future__ import annotations

import math

import pytest
import torch
from tensordict import TensorDict

from aptrl_torchrl.actor_choice import (
    ActorChoiceHook,
    ChosenActor,
    EpisodeEvidence,
    EvidenceChoice,
    TargetChoice,
    make_actor_choice,
)


def test_evidence_is_dropped_once_its_weights_have_changed_too_much():
    """An episode counts for `max_age` updates after it ended; a frozen actor's forever."""
    evidence = EpisodeEvidence(("target", "source"), max_age=100, z=1.0, frozen=("source",))
    evidence.record("target", 10.0, 1000)
    evidence.record("source", 30.0, 1000)
    evidence.advance(60)
    evidence.record("target", 20.0, 1000)  # taken at update 60
    evidence.advance(100)
    assert evidence.mean("target") == 15.0  # both: the first is exactly 100 updates old
    evidence.advance(101)
    assert [e.episode_return for e in evidence.fresh("target")] == [20.0]
    evidence.advance(161)
    assert evidence.fresh("target") == [] and math.isnan(evidence.mean("target"))
    assert evidence.mean("source") == 30.0  # frozen: its weights never changed
    with pytest.raises(ValueError, match="max_age"):
        EpisodeEvidence(("target",), max_age=0, z=1.0)


def test_the_lower_bound_is_the_mean_less_z_pooled_standard_errors():
    """Target returns 10, 14 (mean 12), source 30, 34, 26 (mean 30): pooled variance
    (8 + 32) / (1 + 2) = 40/3; bounds 12 - 2 sqrt(40/3)/sqrt(2), 30 - 2 sqrt(40/3)/sqrt(3)."""
    evidence = EpisodeEvidence(("target", "source"), max_age=10, z=2.0)
    assert evidence.spread() == 0.0  # no actor has two episodes yet
    for value in (10.0, 14.0):
        evidence.record("target", value, 1000)
    for value in (30.0, 34.0, 26.0):
        evidence.record("source", value, 1000)
    sd = math.sqrt(40 / 3)
    assert evidence.spread() == pytest.approx(sd)
    assert evidence.lower_bound("target") == pytest.approx(12 - 2 * sd / math.sqrt(2))
    assert evidence.lower_bound("source") == pytest.approx(30 - 2 * sd / math.sqrt(3))


def episode(choice, actor: str, episode_return: float, steps: int = 10) -> None:
    """`actor` plays one whole training episode through the choice's ledger."""
    for _ in range(steps):
        choice.ledger.acted(actor)
    starts = [1] + [0] * (steps - 1)
    dones = [0] * (steps - 1) + [1]
    totals = [episode_return * (k + 1) / steps for k in range(steps)]
    batch = TensorDict(
        {
            "is_init": torch.tensor(starts).view(steps, 1).bool(),
            ("next", "done"): torch.tensor(dones).view(steps, 1).bool(),
            ("next", "episode_reward"): torch.tensor(totals).view(steps, 1),
            ("next", "reward"): torch.full((steps, 1), episode_return / steps),
        },
        batch_size=[steps],
    )
    choice.observe(batch)


def test_evidence_choice_measures_each_actor_then_plays_the_better_and_deploys_by_bound():
    choice = EvidenceChoice(1, warmup_frames=0, max_age=100, z=1.0)
    assert choice.deployed() == "source"  # no evidence yet: the prior the user brought
    assert choice.act(0, True) == "target"  # neither measured: the target actor first
    episode(choice, "target", 50.0)
    assert choice.act(10, True) == "source"  # the source has no evidence yet
    episode(choice, "source", 80.0)
    assert choice.act(20, True) == "source"  # both fresh: the larger mean plays
    assert choice.act(21, False) == "source"  # an episode keeps its actor
    assert choice.deployed() == "source"
    choice.updated(101, TensorDict())  # the target actor's episode (update 0) is stale now
    assert choice.act(30, True) == "target"
    for value in (90.0, 94.0, 86.0):  # three fresh target episodes at mean 90
        episode(choice, "target", value)
    choice.updated(150, TensorDict())  # the source's is stale too
    assert choice.act(60, True) == "source"
    episode(choice, "source", 91.0)  # one source episode at 91: above 90, but less sure
    columns = choice.columns()
    sd = math.sqrt(32 / 2)  # the target's spread; the source's one episode adds no dof
    assert columns["lower_bound_target"] == pytest.approx(90 - sd / math.sqrt(3))  # 87.7
    assert columns["lower_bound_source"] == pytest.approx(91 - sd)  # 87.0
    assert choice.deployed() == "target"
    assert choice.act(70, True) == "source"  # it plays by the mean, 91 > 90
    assert columns["source_acted"] == pytest.approx(4 / 6)  # of the 6 frames acted before


def test_a_resumed_choice_decides_as_the_uninterrupted_one():
    first = make_actor_choice("evidence", 2, 0, max_age=50, z=0.5)
    episode(first, "source1", 30.0)
    episode(first, "target", 10.0)
    first.updated(20, TensorDict())
    again = make_actor_choice("evidence", 2, 0, max_age=50, z=0.5)
    again.load_state_dict(first.state_dict())
    for choice in (first, again):
        assert choice.act(100, True) == "source"  # source 0 was never measured
        episode(choice, "source", 20.0)
    assert again.state_dict() == first.state_dict()
    assert again.deployed() == first.deployed() == "source1"


def test_impossible_choices_are_refused():
    with pytest.raises(ValueError, match="choice rule must be one of"):
        make_actor_choice("best", 1, 0)
    with pytest.raises(ValueError, match="no source actor"):
        make_actor_choice("evidence", 0, 0)
    assert isinstance(make_actor_choice("target", 0, 100), TargetChoice)  # SAC's


def test_the_choice_in_a_torchrl_trainer(tmp_path):
    """`ChosenActor` as the collector's policy and `ActorChoiceHook` on torchrl's `Trainer`:
    the source plays the warm-up, every batch reaches the choice's ledger, the update count
    reaches its evidence, and the choice's state is the Trainer's."""
    from helpers import apt_trainer, untrained_halfcheetah_checkpoint
    from test_driver import SAC, TASK
    from torchrl.collectors import Collector
    from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer
    from torchrl.envs import StepCounter

    from aptrl_torchrl import make_env
    from aptrl_torchrl.run import build_apt_loss

    source, *_ = untrained_halfcheetah_checkpoint(tmp_path / "source.pt")
    env = make_env(TASK, seed=0)
    env.append_transform(StepCounter(25))
    loss, actor = build_apt_loss(env, source, SAC)
    choice = make_actor_choice("evidence", 1, 100, source_frames=100, max_age=1000)
    policy = ChosenActor(choice, actor, loss.source_actors, env.action_spec)
    buffer = TensorDictReplayBuffer(storage=LazyTensorStorage(1000), batch_size=16)
    collector = Collector(env, policy, frames_per_batch=50, total_frames=250)
    trainer = apt_trainer(collector, loss, 250, 10, buffer)
    hook = ActorChoiceHook(policy)
    hook.register(trainer)
    trainer.train()
    assert choice.ledger.frames == 250
    acting = buffer.storage._storage["acting"][:250].reshape(-1)  # who played each frame
    assert (acting[:100] == 1).all() and (acting[100:125] == 0).all()  # source, then target
    assert choice.ledger.episodes["source"] >= 4  # the warm-up's four 25-frame episodes
    assert choice.ledger.episodes.get("target", 0) >= 1  # measured once the warm-up ended
    assert choice.evidence.updates == trainer._optim_count == 50
    assert trainer._modules["actor_choice"] is hook  # saved with the Trainer's modules
    state = hook.state_dict()
    assert state["frames"] == 250 and state["choice"] == choice.state_dict()
    assert policy.deployed_actor() is policy.actor(choice.deployed())


@pytest.mark.parametrize("rule", ["worth", "evidence"])
def test_before_any_frame_one_source_or_else_the_target_actor_is_deployed(rule):
    """No evidence at frame 0: the one source the user brought; of several, the target actor
    (a blind pick may be the harmful one); after a frame, the rule decides (here with no
    episode or reward-rate comparison yet, source 0)."""
    assert make_actor_choice(rule, 1, 100).deployed() == "source"
    several = make_actor_choice(rule, 2, 100)
    assert several.deployed() == "target"
    several.act(0, True)
    several.observe(
        TensorDict(
            {
                "is_init": torch.ones(1, 1, dtype=torch.bool),
                ("next", "done"): torch.zeros(1, 1, dtype=torch.bool),
                ("next", "episode_reward"): torch.zeros(1, 1),
                ("next", "reward"): torch.zeros(1, 1),
            },
            batch_size=[1],
        )
    )
    assert several.deployed() == "source"


def test_the_run_curves_show_who_acted_who_was_deployed_and_why():
    import matplotlib.pyplot as plt

    from aptrl_torchrl.analysis.curves import plot_choice

    rows = [
        {"frames": 0, "source_acted": 0.0, "deployed_source": 1.0},
        {
            "frames": 50,
            "source_acted": 0.8,
            "deployed_source": 0.0,
            "lower_bound_target": 9.0,
            "lower_bound_source": 7.0,
        },
    ]
    fig, ax = plt.subplots()
    plot_choice(rows, ax)
    labels = [line.get_label() for line in ax.get_lines()]
    assert labels == ["source acted", "source deployed"]
    twin = fig.axes[1]
    assert [line.get_label() for line in twin.get_lines()] == ["source", "target"]
    assert list(twin.get_lines()[1].get_ydata()) == [9.0]
    plt.close(fig)


def test_without_a_fresh_target_episode_a_source_is_deployed_only_while_it_earns_more():
    """The warm-up measured the source (one episode) and random actions, not the target
    actor: the source is deployed only if its reward per step is at least the random frames';
    once the target actor has a fresh episode, the lower bounds decide."""
    for source_return, deployed in ((-30.0, "target"), (30.0, "source")):
        choice = EvidenceChoice(1, warmup_frames=0, max_age=100, z=1.0)
        episode(choice, "source", source_return)
        episode(choice, "random", 0.0)
        assert choice.deployed() == deployed
        episode(choice, "target", -50.0)
        assert choice.deployed() == "source"  # -30 or 30 against the target actor's -50
