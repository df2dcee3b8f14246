"""The run-folder layout, owned here and shared by the scripts, the sweeps and the results:
one run lives in its launch folder; several seeds of one launch live in `seed<k>/` below it;
a sweep's job of several seeds is `seeds<a>_<b>_.../` and each result `seed<k>/`."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

SEED_PREFIX = "seed"


def seed_folder(seed: int) -> str:
    """The folder name of the run of `seed` (`seed<k>`)."""
    return f"{SEED_PREFIX}{seed}"


def seed_of_folder(name: str) -> int | None:
    """The seed of a `seed<k>` folder name (None for any other name)."""
    digits = name.removeprefix(SEED_PREFIX)
    return int(digits) if name.startswith(SEED_PREFIX) and digits.isdigit() else None


def run_folders(base: Path, seeds: Sequence[int]) -> list[Path]:
    """One folder per seed: `base` itself for one run, `base/seed<k>` for several."""
    return [base] if len(seeds) == 1 else [base / seed_folder(seed) for seed in seeds]


def job_folder(cell: Path, seeds: Sequence[int]) -> Path:
    """A sweep job's folder below its cell: `seed<k>` for one seed, `seeds<a>_<b>...` for a
    fused job of several."""
    if len(seeds) == 1:
        return cell / seed_folder(seeds[0])
    return cell / (f"{SEED_PREFIX}s" + "_".join(map(str, seeds)))
