"""`SourceFloor` (`ChoiceSettings.source_floor`): a source's best weights are kept and put back
when one of its training episodes earns less per step than its first, unchanged one."""

from __future__ import annotations

from dataclasses import replace

import pytest
import torch
from test_driver import SAC, TASK, constant_source, settings

from aptrl_torchrl import make_env
from aptrl_torchrl.run import Run, build_apt_loss, make_updater
from aptrl_torchrl.run.settings import ChoiceSettings

ACTION_DIMS = 6  # HalfCheetah's


def floor_run(tmp_path, sources: int = 1) -> Run:
    env = make_env(TASK, seed=0)
    torch.manual_seed(0)
    paths = [constant_source(tmp_path / f"source{i}.pt", 0.5 - i) for i in range(sources)]
    loss, actor = build_apt_loss(env, paths if sources > 1 else paths[0], SAC)
    run_settings = replace(settings(0, total_frames=150), choice=ChoiceSettings(source_floor=True))
    sources = loss.source_actors
    return Run(run_settings, tmp_path / "run", loss, actor, env=env, source_actor=sources)


def last_bias(run: Run, i: int = 0) -> torch.Tensor:
    """Source `i`'s output bias (loc, then scale): the constant source's action."""
    params = run.loss.source_params(i).data
    return next(v for v in params.values(True, True) if v.shape == (2 * ACTION_DIMS,))


def first_critic_weight(run: Run, kind: str, i: int = 0) -> torch.Tensor:
    return next(iter(run.loss.source_params(i, kind).data.values(True, True)))


def set_source(run: Run, updater, action: float, critic: float, i: int = 0) -> None:
    """Source `i`'s weights as training would leave them: its action, and a critic marker."""
    with torch.no_grad():
        last_bias(run, i)[:ACTION_DIMS] = torch.atanh(torch.tensor(action))
        for kind in ("qvalue", "target_qvalue"):
            first_critic_weight(run, kind, i).fill_(critic)
    if hasattr(updater, "fused"):  # the ensembles hold the weights between two syncs
        updater.fused.read_back()


def episode(run: Run, rate: float, actor: str = "source") -> None:
    """One more whole training episode of `actor` (a source), earning `rate` per step."""
    ledger = run.choice.ledger
    ledger.episodes[actor] = ledger.episodes.get(actor, 0) + 1
    ledger.episode_rates[actor] = rate


def source_now(run: Run, updater, i: int = 0) -> tuple[float, float, float]:
    """Source `i`'s action, its critic's and its delayed critic's marker, as the updater holds
    them."""
    updater.sync()
    action = float(torch.tanh(last_bias(run, i)[0]))
    return (
        round(action, 4),
        float(first_critic_weight(run, "qvalue", i).flatten()[0]),
        float(first_critic_weight(run, "target_qvalue", i).flatten()[0]),
    )


@pytest.mark.parametrize("fast", [True, False])
def test_a_source_below_its_floor_gets_its_best_weights_back(tmp_path, fast):
    """Floor: the first episode's 1.0 per step. The best episode (2.0, after updates began)
    keeps the weights of action 0.3; an episode below the floor (0.5) puts them, and their
    critics, back; one between floor and best (1.5) changes nothing. A source reviewed with no
    new episode is left alone."""
    run = floor_run(tmp_path)
    updater = make_updater([run], fast)
    floor = run.choice.floor
    episode(run, 1.0)  # the unchanged source (action 0.5) sets the floor
    updater.keep_sources()
    run.updates = 50
    set_source(run, updater, 0.3, critic=3.0)
    episode(run, 2.0)  # the best so far: these weights are kept
    updater.keep_sources()
    set_source(run, updater, -0.7, critic=7.0)
    assert not floor.due(run.choice.ledger)
    updater.keep_sources()  # nothing new: nothing changes
    assert source_now(run, updater) == (-0.7, 7.0, 7.0)
    episode(run, 0.5)  # below the floor: the best weights come back
    updater.keep_sources()
    assert source_now(run, updater) == (0.3, 3.0, 3.0)
    assert floor.restores == 1
    set_source(run, updater, 0.1, critic=1.0)
    episode(run, 1.5)  # above the floor, below the best
    updater.keep_sources()
    assert source_now(run, updater) == (0.1, 1.0, 1.0) and floor.restores == 1
    again = floor_run(tmp_path / "again").choice.floor
    again.load_state_dict(floor.state_dict())
    assert (again.kept[0].floor, again.kept[0].best, again.restores) == (1.0, 2.0, 1)
    assert again.kept[0].episodes == 4


@pytest.mark.parametrize("fast", [True, False])
def test_a_trained_floor_keeps_no_untrained_critic(tmp_path, fast):
    """The warm-up's unchanged source (before any update) keeps its actor only, so a fall
    below the floor puts back the actor and leaves the critic as training left it; the best
    episode after updates began keeps its critic too."""
    run = floor_run(tmp_path)
    updater = make_updater([run], fast)
    episode(run, 1.0)  # the warm-up: no update yet
    updater.keep_sources()
    run.updates = 50
    set_source(run, updater, -0.7, critic=7.0)
    episode(run, 0.5)  # below the floor: the unchanged actor, the trained critic
    updater.keep_sources()
    assert source_now(run, updater) == (0.5, 7.0, 7.0)
    set_source(run, updater, 0.3, critic=3.0)
    episode(run, 2.0)  # the best, after updates: actor and critic kept
    updater.keep_sources()
    set_source(run, updater, -0.7, critic=9.0)
    episode(run, 0.0)
    updater.keep_sources()
    assert source_now(run, updater) == (0.3, 3.0, 3.0)
    assert run.choice.floor.restores == 2


@pytest.mark.parametrize("fast", [True, False])
def test_each_source_has_its_own_floor(tmp_path, fast):
    """Two sources: source 1 falling below its floor gets its own best weights back; source 0,
    with no new episode, keeps what training left it."""
    run = floor_run(tmp_path, sources=2)
    updater = make_updater([run], fast)
    run.updates = 50  # updates have begun: the critics are kept too
    unchanged = source_now(run, updater, 1)  # action -0.5, its critic as loaded
    episode(run, 1.0, "source1")
    episode(run, -5.0, "source")  # source 0's floor: far below
    updater.keep_sources()
    set_source(run, updater, 0.2, critic=2.0, i=1)
    set_source(run, updater, 0.9, critic=9.0, i=0)
    episode(run, 0.0, "source1")  # below source 1's floor
    updater.keep_sources()
    assert source_now(run, updater, 1) == unchanged and unchanged[0] == -0.5
    assert source_now(run, updater, 0) == (0.9, 9.0, 9.0)
    assert [kept.restores for kept in run.choice.floor.kept] == [0, 1]


def test_a_floor_needs_a_source(tmp_path):
    from aptrl_torchrl.run import build_sac_loss

    env = make_env(TASK, seed=0)
    loss, actor = build_sac_loss(env, SAC)
    with pytest.raises(ValueError, match="source_floor keeps APT-RL's source actors"):
        floor = ChoiceSettings(source_floor=True)
        Run(replace(settings(0), choice=floor), tmp_path / "sac", loss, actor, env=env)
