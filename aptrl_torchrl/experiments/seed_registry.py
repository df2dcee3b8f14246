"""The seed registry (`trainers/config/seed_registry.yaml`): every seed set, its role
(selection or verdict) and the experiments that used it, and the rule that keeps verdicts
held out: no verdict experiment shares a seed with a selection experiment."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import yaml

ROLES = ("selection", "verdict")


@dataclass(frozen=True)
class SeedSet:
    """One set of run seeds: its role, the experiments that used it, the verdicts made on it
    before it became a selection set, and the experiments it is kept for."""

    seeds: tuple[int, ...]
    role: str
    experiments: tuple[str, ...] = ()
    verdicts_before: tuple[str, ...] = ()
    reserved_for: tuple[str, ...] = ()
    note: str = ""

    def __post_init__(self) -> None:
        if self.role not in ROLES:
            raise ValueError(f"role must be one of {ROLES}, got {self.role!r} for {self.seeds}.")
        if self.verdicts_before and self.role != "selection":
            raise ValueError(f"verdicts_before belongs to a selection set, not {self.seeds}.")

    @property
    def users(self) -> tuple[str, ...]:
        return self.experiments + self.verdicts_before


@dataclass(frozen=True)
class SeedRegistry:
    sets: tuple[SeedSet, ...] = field(default_factory=tuple)

    @classmethod
    def load(cls, path: Path) -> SeedRegistry:
        raw = yaml.safe_load(Path(path).read_text())
        return cls(
            tuple(
                SeedSet(**{k: tuple(v) if isinstance(v, list) else v for k, v in s.items()})
                for s in raw["sets"]
            )
        )

    def role_of(self, experiment: str) -> str:
        """`verdict` for an experiment that judged (also on a set chosen on later), else
        `selection`."""
        roles = {
            "verdict" if experiment in s.verdicts_before else s.role
            for s in self.sets
            if experiment in s.users
        }
        if len(roles) != 1:
            raise ValueError(f"{experiment} has {len(roles)} roles in the seed registry.")
        return roles.pop()

    def problems(self, experiments: Mapping[str, Sequence[int]]) -> list[str]:
        """What breaks the registry's rules, for `experiments` (name -> its run seeds):
        an experiment missing or misfiled, a seed set listed twice, and every verdict that
        shares a seed with a selection experiment (other than `verdicts_before`)."""
        found = []
        listed = [tuple(sorted(s.seeds)) for s in self.sets]
        found += [f"seed set {s} is listed twice" for s in set(listed) if listed.count(s) > 1]
        for name, seeds in experiments.items():
            owners = [s for s in self.sets if name in s.users]
            if not owners:
                found.append(f"{name} (seeds {list(seeds)}) is in no seed set")
            elif not any(set(seeds) <= set(s.seeds) for s in owners):
                found.append(f"{name}'s seeds {list(seeds)} are in none of its sets")
        for name in {n for s in self.sets for n in s.users} - set(experiments):
            found.append(f"the registry names {name}, which is no experiment")
        selection = {
            name: set(seeds)
            for name, seeds in experiments.items()
            if any(name in s.experiments and s.role == "selection" for s in self.sets)
        }
        for name, seeds in experiments.items():
            if any(name in s.users for s in self.sets) and self.role_of(name) != "verdict":
                continue
            allowed = {n for s in self.sets if name in s.verdicts_before for n in s.experiments}
            for other, chosen in selection.items():
                shared = set(seeds) & chosen
                if shared and other not in allowed:
                    found.append(f"verdict {name} shares seeds {sorted(shared)} with {other}")
        for s in self.sets:
            for name in s.reserved_for:
                if name in experiments and name not in s.users:
                    found.append(f"{name} ran but is still only reserved for {list(s.seeds)}")
        return found
