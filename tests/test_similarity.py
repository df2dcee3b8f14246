"""Task similarity (Algorithm 2) at a small fixed budget."""

from __future__ import annotations

import pytest

from aptrl_torchrl.analysis.similarity import (
    TaskModels,
    TrainConfig,
    collect_random_transitions,
    rank_sources,
    similarity,
)

CONFIG = TrainConfig(epochs=30)
M = 3000


@pytest.fixture(scope="module")
def models():
    fitted = {
        lvl: TaskModels.fit(f"halfcheetah/damping/{lvl}", M, 0, CONFIG)
        for lvl in ("source", "T1", "T4")
    }
    fitted["source-again"] = TaskModels.fit("halfcheetah/damping/source", M, 1, CONFIG)
    return fitted


def test_random_transitions_have_the_env_shapes():
    data = collect_random_transitions("ant/legs/T2", 200, seed=0)
    assert data.observation.shape == data.next_observation.shape == (200, 27)
    assert data.action.shape == (200, 8) and data.reward.shape == (200,)
    assert data.action.abs().max() <= 1.0


def test_a_task_against_itself_is_within_model_error(models):
    own_error, _ = similarity(models["source"], models["source-again"], "pseudocode")
    text, _ = similarity(models["source"], models["source-again"], "text")
    calibrated, calibrated_r = similarity(models["source"], models["source-again"], "calibrated")
    assert text < 1.1 * own_error
    assert abs(calibrated) < 0.1 * own_error
    assert abs(calibrated_r) < 0.1


@pytest.mark.parametrize("variant", ["text", "model_gap", "calibrated"])
def test_more_damping_is_less_similar(models, variant):
    t1 = similarity(models["source"], models["T1"], variant)
    t4 = similarity(models["source"], models["T4"], variant)
    assert t4[0] > t1[0]


def test_rank_sources_orders_by_similarity(models):
    ranked = rank_sources(models["T1"], [models["T4"], models["source"]])
    assert [task for task, *_ in ranked] == ["halfcheetah/damping/source", "halfcheetah/damping/T4"]


def test_unknown_variant(models):
    with pytest.raises(ValueError, match="calibrated"):
        similarity(models["source"], models["T1"], "mirror")
