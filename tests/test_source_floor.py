"""`SourceFloor` (`RunSettings.source_floor`): a source's best weights are kept and put back
when one of its training episodes earns less per step than its first, unchanged one."""

from __future__ import annotations

from dataclasses import replace

import pytest
import torch
from test_driver import SAC, TASK, constant_source, settings

from aptrl_torchrl import make_env
from aptrl_torchrl.run import Run, build_apt_loss, make_updater

ACTION_DIMS = 6  # HalfCheetah's


def floor_run(tmp_path) -> Run:
    env = make_env(TASK, seed=0)
    torch.manual_seed(0)
    loss, actor = build_apt_loss(env, constant_source(tmp_path / "source.pt"), SAC)
    run_settings = replace(settings(0, total_frames=150), source_floor=True)
    sources = loss.source_actors
    return Run(run_settings, tmp_path / "run", loss, actor, env=env, source_actor=sources)


def last_bias(run: Run) -> torch.Tensor:
    """The source actor's output bias (loc, then scale): the constant source's action."""
    params = run.loss.source_params(0).data
    return next(v for v in params.values(True, True) if v.shape == (2 * ACTION_DIMS,))


def first_critic_weight(run: Run, kind: str) -> torch.Tensor:
    return next(iter(run.loss.source_params(0, kind).data.values(True, True)))


def set_source(run: Run, updater, action: float, critic: float) -> None:
    """The source's weights as training would leave them: its action, and a critic marker."""
    with torch.no_grad():
        last_bias(run)[:ACTION_DIMS] = torch.atanh(torch.tensor(action))
        for kind in ("qvalue", "target_qvalue"):
            first_critic_weight(run, kind).fill_(critic)
    if hasattr(updater, "fused"):  # the ensembles hold the weights between two syncs
        updater.fused.read_back()


def episode(run: Run, rate: float) -> None:
    """One more whole training episode of the source, earning `rate` per step."""
    run.ledger.episodes["source"] = run.ledger.episodes.get("source", 0) + 1
    run.ledger.episode_rates["source"] = rate


def source_now(run: Run, updater) -> tuple[float, float, float]:
    """The source's action, its critic's and its delayed critic's marker, as the updater holds
    them."""
    updater.sync()
    action = float(torch.tanh(last_bias(run)[0]))
    return (
        round(action, 4),
        float(first_critic_weight(run, "qvalue").flatten()[0]),
        float(first_critic_weight(run, "target_qvalue").flatten()[0]),
    )


@pytest.mark.parametrize("fast", [True, False])
def test_a_source_below_its_floor_gets_its_best_weights_back(tmp_path, fast):
    """Floor: the first episode's 1.0 per step. The best episode (2.0) keeps the weights of
    action 0.3; an episode below the floor (0.5) puts them, and their critics, back; one
    between floor and best (1.5) changes nothing. A source reviewed with no new episode is
    left alone."""
    run = floor_run(tmp_path)
    updater = make_updater([run], fast)
    floor = run.source_floor
    episode(run, 1.0)  # the unchanged source (action 0.5) sets the floor
    updater.keep_sources()
    set_source(run, updater, 0.3, critic=3.0)
    episode(run, 2.0)  # the best so far: these weights are kept
    updater.keep_sources()
    set_source(run, updater, -0.7, critic=7.0)
    assert not floor.due(run.ledger)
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
    again = floor_run(tmp_path / "again").source_floor
    again.load_state_dict(floor.state_dict())
    assert (again.kept[0].floor, again.kept[0].best, again.restores) == (1.0, 2.0, 1)
    assert again.kept[0].episodes == 4


def test_a_floor_needs_a_source(tmp_path):
    from aptrl_torchrl.run import build_sac_loss

    env = make_env(TASK, seed=0)
    loss, actor = build_sac_loss(env, SAC)
    with pytest.raises(ValueError, match="source_floor keeps APT-RL's source actors"):
        Run(replace(settings(0), source_floor=True), tmp_path / "sac", loss, actor, env=env)
