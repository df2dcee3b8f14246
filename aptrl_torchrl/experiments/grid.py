"""An experiment's grid: algorithms x tasks x seeds, expanded into jobs (one process each).

An experiment is plain data (`trainers/config/experiment/<name>.yaml`):

    name: halfcheetah_slice1
    frames: 15000                 # collector.total_frames of every run
    seeds: [0, 1, 2, 3, 4]
    overrides: [eval.interval=1500]          # for every run
    script_overrides:             # for every cell of a script, before the cell's own
      apt: [source_floor=false]
    algorithms:                   # cell name -> the script and its overrides
      sac: {script: sac, overrides: [collector.init_random_frames=2000]}
      repaint: {script: repaint, fused: false}   # one process per seed
      zeroshot: {script: zeroshot, seeds: [0]}   # its own seeds
    grid:
      - tasks: [halfcheetah/damping/T1, halfcheetah/damping/T2]
        algorithms: [sac, repaint]
    similarity:                   # Algorithm alg:task_sim, one job per family and seed
      families: [halfcheetah-damping]
      seeds: [0, 1, 2]

A fused algorithm runs all its pending seeds in one process (`seeds=[...]`: one fused
ensemble); the others run one process per seed.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from aptrl_torchrl.run_layout import job_folder, seed_folder

SCRIPTS = ("sac", "apt", "finetune", "zeroshot", "repaint")


def merge_overrides(*groups: Iterable[str]) -> tuple[str, ...]:
    """Hydra overrides, later groups replacing earlier ones that set the same key."""
    merged: dict[str, str] = {}
    for group in groups:
        for override in group:
            key, sep, _ = override.partition("=")
            if not sep:
                raise ValueError(f"override {override!r} is not key=value.")
            merged.pop(key, None)
            merged[key] = override
    return tuple(merged.values())


@dataclass(frozen=True)
class Algorithm:
    """A cell of the grid: a training script and its overrides."""

    name: str
    script: str
    overrides: tuple[str, ...] = ()
    fused: bool = True
    seeds: tuple[int, ...] | None = None  # None: the experiment's seeds

    def __post_init__(self) -> None:
        if self.script not in SCRIPTS:
            raise ValueError(
                f"algorithm {self.name!r}: unknown script {self.script!r} (one of {SCRIPTS})."
            )


@dataclass(frozen=True)
class Job:
    """One process: `seeds` of `algorithm` on `task` (several seeds only when fused)."""

    experiment: str
    task: str
    algorithm: Algorithm
    seeds: tuple[int, ...]
    frames: int
    overrides: tuple[str, ...] = ()

    @property
    def folder(self) -> Path:
        """The job's run folder, relative to the sweep's runs root."""
        return job_folder(Path(self.experiment, self.task, self.algorithm.name), self.seeds)

    def run_folder(self, seed: int) -> Path:
        """Where the run of `seed` lives (the scripts' layout: `seed<k>/` below a fused job)."""
        return self.folder if len(self.seeds) == 1 else self.folder / seed_folder(seed)

    def result_folder(self, seed: int) -> Path:
        """Where the run's small files go, relative to the results root."""
        return Path(self.experiment, self.task, self.algorithm.name, seed_folder(seed))

    @property
    def cell(self) -> str:
        return self.algorithm.name

    @property
    def name(self) -> str:
        return f"{self.task} {self.algorithm.name} seeds={list(self.seeds)}"


@dataclass(frozen=True)
class SimilarityJob:
    """One run of `trainers/similarity.py` (paper Algorithm `alg:task_sim`) for a task family
    and seed; its table goes to `<results>/<experiment>/similarity/<family>_seed<k>.csv`."""

    experiment: str
    family: str
    seed: int
    overrides: tuple[str, ...] = ()

    cell = "similarity"

    @property
    def task(self) -> str:
        return self.family

    @property
    def seeds(self) -> tuple[int, ...]:
        return (self.seed,)

    @property
    def name(self) -> str:
        return f"similarity {self.family} seed={self.seed}"

    @property
    def result(self) -> Path:
        return Path(self.experiment, "similarity", f"{self.family}_seed{self.seed}.csv")


@dataclass(frozen=True)
class Experiment:
    name: str
    frames: int
    seeds: tuple[int, ...]
    algorithms: Mapping[str, Algorithm]
    cells: tuple[tuple[str, str], ...]  # (task, algorithm name), in launch order
    overrides: tuple[str, ...] = ()
    description: str = ""
    similarity: Mapping[str, Any] = field(default_factory=dict)  # families, seeds, overrides
    extra: Mapping[str, Any] = field(default_factory=dict)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Experiment:
        """Validate and build an experiment from its plain-data form (module docstring)."""
        missing = {"name", "frames", "seeds", "algorithms", "grid"} - set(data)
        if missing:
            raise ValueError(f"experiment lacks {sorted(missing)}.")
        seeds = tuple(int(s) for s in data["seeds"])
        if not seeds or len(set(seeds)) != len(seeds):
            raise ValueError(f"experiment seeds must be distinct and non-empty, got {seeds}.")
        if int(data["frames"]) <= 0:
            raise ValueError(f"experiment frames must be positive, got {data['frames']}.")
        per_script = {
            script: tuple(overrides or ())
            for script, overrides in (data.get("script_overrides") or {}).items()
        }
        unknown = set(per_script) - set(SCRIPTS)
        if unknown:
            raise ValueError(f"script_overrides names {sorted(unknown)}, not among {SCRIPTS}.")
        algorithms = {
            name: Algorithm(
                name,
                spec["script"],
                merge_overrides(per_script.get(spec["script"], ()), spec.get("overrides") or ()),
                bool(spec.get("fused", True)),
                None if spec.get("seeds") is None else tuple(int(x) for x in spec["seeds"]),
            )
            for name, spec in data["algorithms"].items()
        }
        cells: list[tuple[str, str]] = []
        for block in data["grid"]:
            for task in block["tasks"]:
                for algorithm in block["algorithms"]:
                    if algorithm not in algorithms:
                        raise ValueError(
                            f"grid names algorithm {algorithm!r}, not among {sorted(algorithms)}."
                        )
                    if (task, algorithm) not in cells:
                        cells.append((task, algorithm))
        known = {
            "name",
            "frames",
            "seeds",
            "algorithms",
            "grid",
            "overrides",
            "script_overrides",
            "description",
            "similarity",
        }
        return cls(
            name=str(data["name"]),
            frames=int(data["frames"]),
            seeds=seeds,
            algorithms=algorithms,
            cells=tuple(cells),
            overrides=tuple(data.get("overrides") or ()),
            description=str(data.get("description") or ""),
            similarity=dict(data.get("similarity") or {}),
            extra={k: v for k, v in data.items() if k not in known},
        )

    def seeds_of(self, algorithm: str) -> tuple[int, ...]:
        """The seeds of `algorithm`'s cells (its own `seeds`, or the experiment's)."""
        return self.algorithms[algorithm].seeds or self.seeds

    def jobs(self, pending: Mapping[tuple[str, str], Iterable[int]] | None = None) -> list[Job]:
        """The jobs of every cell, for its `pending` seeds (default: all seeds)."""
        jobs = []
        for task, name in self.cells:
            algorithm = self.algorithms[name]
            seeds = self.seeds_of(name) if pending is None else tuple(pending.get((task, name), ()))
            groups = [seeds] if algorithm.fused else [(seed,) for seed in seeds]
            jobs += [
                Job(self.name, task, algorithm, group, self.frames, self.overrides)
                for group in groups
                if group
            ]
        return jobs

    def similarity_jobs(self) -> list[SimilarityJob]:
        """`similarity.families` x `similarity.seeds` (default: the experiment's seeds)."""
        spec = self.similarity
        seeds = spec.get("seeds") or self.seeds
        overrides = tuple(spec.get("overrides") or ())
        return [
            SimilarityJob(self.name, family, int(seed), overrides)
            for family in spec.get("families") or ()
            for seed in seeds
        ]
