"""The seed registry keeps verdicts held out: every experiment is filed, and no verdict shares
a seed with a selection experiment, except the four overlaps recorded from the past."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from aptrl_torchrl.experiments.seed_registry import SeedRegistry, SeedSet

ROOT = Path(__file__).resolve().parents[1]
REGISTRY = ROOT / "trainers" / "config" / "seed_registry.yaml"
# the sets judged on first and chosen on later (their selection experiment, their verdicts):
# fixed here, so that a new overlap cannot be filed as a past one
PAST_OVERLAPS = {
    (100, 101, 102, 103, 104): ("apt_heldout", "multi_source_heldout"),
    (400, 401, 402, 403, 404): ("floor_trained_fresh",),
    (500, 501, 502, 503, 504): ("source_alpha_fresh",),
    (600, 601, 602, 603, 604): ("multi_source_verdict",),
}
ROLE_NAMES = {"selection": "selection", "verdict": "held-out"}  # the experiments' seeds_role


def shipped_experiments() -> dict[str, dict]:
    folder = ROOT / "trainers" / "config" / "experiment"
    return {p.stem: yaml.safe_load(p.read_text()) for p in sorted(folder.glob("*.yaml"))}


def test_every_experiment_is_filed_and_no_verdict_shares_a_selection_seed():
    registry = SeedRegistry.load(REGISTRY)
    experiments = {name: spec["seeds"] for name, spec in shipped_experiments().items()}
    assert registry.problems(experiments) == []


def test_the_past_overlaps_are_the_four_recorded_ones():
    registry = SeedRegistry.load(REGISTRY)
    recorded = {s.seeds: s.verdicts_before for s in registry.sets if s.verdicts_before}
    assert recorded == PAST_OVERLAPS
    assert all(s.note for s in registry.sets if s.verdicts_before)


def test_each_experiment_says_the_role_the_registry_gives_it():
    """The role an experiment's report prints (`seeds_role`) is the registry's."""
    registry = SeedRegistry.load(REGISTRY)
    for name, spec in shipped_experiments().items():
        if "seeds_role" in spec:
            assert spec["seeds_role"] == ROLE_NAMES[registry.role_of(name)], name


def test_a_new_verdict_on_selection_seeds_is_caught():
    registry = SeedRegistry.load(REGISTRY)
    experiments = {name: spec["seeds"] for name, spec in shipped_experiments().items()}
    sets = (*registry.sets, SeedSet((100, 101), "verdict", ("new_verdict",)))
    found = SeedRegistry(sets).problems({**experiments, "new_verdict": [100, 101]})
    assert "verdict new_verdict shares seeds [100, 101] with source_floor" in found
    chooser = SeedRegistry((*registry.sets, SeedSet((200, 205), "selection", ("chooser",))))
    found = chooser.problems({**experiments, "chooser": [200, 205]})
    assert "verdict halfcheetah_100k shares seeds [200] with chooser" in found


def test_an_unfiled_experiment_and_a_bad_role_are_refused():
    registry = SeedRegistry.load(REGISTRY)
    experiments = {name: spec["seeds"] for name, spec in shipped_experiments().items()}
    assert registry.problems({**experiments, "unfiled": [5]}) == [
        "unfiled (seeds [5]) is in no seed set"
    ]
    with pytest.raises(ValueError, match="role must be one of"):
        SeedSet((1,), "held-out")
