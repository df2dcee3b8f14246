"""`WarmupSchedule`: who acts in each frame of the warm-up (`collector.init_random_frames`).

APT-RL's sources act for the warm-up's first `source_frames` frames, uniform random actions
for the rest. Several sources share those frames: one equal block each, source 0 first, each
block from a reset; or (`probe_frames`) a probe of that many frames each, from a reset, then
the candidate of the largest probe reward per step for the rest (docs/design.md section 21).
With `random_probe`, random actions are one more candidate, probed after the sources (one
source too). Probes that do not fit in the source frames do not run (`probes_do_not_fit`).
"""

from __future__ import annotations

import warnings
from typing import Any

from .ledger import EpisodeLedger
from .names import source_name


def probed_candidates(
    sources: int, source_frames: int, probe_frames: int | None, random_probe: bool
) -> int:
    """How many warm-up candidates play a probe (`CollectSettings.source_probe_frames`): the
    `sources`, and random actions where `random_probe`; 0 where no probes run (no probe
    length, one candidate, or probes that would fill the `source_frames`: then the sources
    share them in equal blocks, `probes_do_not_fit` says so)."""
    candidates = sources + int(random_probe)
    if probe_frames is None or candidates < 2:
        return 0
    return candidates if candidates * probe_frames < source_frames else 0


def probes_do_not_fit(
    sources: int, source_frames: int, probe_frames: int | None, random_probe: bool
) -> str | None:
    """Why the probes asked for do not run (a warning for the run's log), or None: they run,
    or none were asked for (no probe length, one source without `random_probe`, or no
    source-acted frames: the warm-up is all random already)."""
    candidates = sources + int(random_probe)
    if probe_frames is None or candidates < 2 or not source_frames:
        return None
    if probed_candidates(sources, source_frames, probe_frames, random_probe):
        return None
    return (
        f"{candidates} warm-up probes of {probe_frames} frames do not fit in the "
        f"{source_frames} source-acted warm-up frames: no probe runs, and "
        + ("the sources share them in equal blocks" if sources > 1 else "the source acts in all")
        + " (lengthen the warm-up or shorten collector.source_probe_frames)."
    )


class WarmupSchedule:
    """The warm-up's actor at each frame (module docstring); the one candidate chosen after the
    probes is kept (`state_dict`)."""

    def __init__(
        self,
        sources: int,
        source_frames: int,
        probe_frames: int | None = None,
        random_probe: bool = False,
    ) -> None:
        self.sources = sources
        self.source_frames = source_frames if sources else 0  # others: all random
        self.random_probe = bool(sources) and random_probe
        probing = (sources, self.source_frames, probe_frames, self.random_probe)
        probed = probed_candidates(*probing)
        if why := probes_do_not_fit(*probing):
            warnings.warn(why, stacklevel=3)
        self.probe_frames = probe_frames if probed else None
        self.candidates = probed or sources
        self.after_probes = 0  # the candidate that plays the rest (index; `sources`: random)

    def block(self, frame: int) -> int | None:
        """The candidate of frame `frame` of the source frames: an equal block's source, or a
        probe's candidate (`sources` for random actions); None after the probes."""
        if self.probe_frames is None:
            return frame * self.sources // self.source_frames
        block = frame // self.probe_frames
        return block if block < self.candidates else None

    def actor(self, frame: int, ledger: EpisodeLedger) -> str:
        """The actor of warm-up frame `frame` (a `names` name); after the probes, the best
        candidate, chosen from `ledger` at the first frame after them."""
        if frame >= self.source_frames:
            return "random"
        block = self.block(frame)
        if block is None:
            if frame == self.candidates * self.probe_frames:
                self.after_probes = self._best_candidate(ledger)
            block = self.after_probes
        return "random" if block == self.sources else source_name(block)

    def _best_candidate(self, ledger: EpisodeLedger) -> int:
        """The source of the largest probe reward per step, or random actions
        (`random_probe`) where those earned more per step."""
        best = ledger.best_source()
        if self.random_probe and ledger.reward_rate("random") > ledger.reward_rate(
            source_name(best)
        ):
            return self.sources
        return best

    def ends_block(self, frame: int) -> bool:
        """Whether warm-up frame `frame` starts another block or probe, so that the driver
        ends the episodes before it and every block or probe starts from a reset (with
        probes, the source frames' end too): a source's warm-up reward rate is then measured
        from the states it meets alone, not from the gait the previous one left. One source
        without probes: never."""
        if self.candidates < 2 or not 0 < frame <= self.source_frames:
            return False
        if frame == self.source_frames:
            return self.probe_frames is not None
        return self.block(frame) != self.block(frame - 1)

    def state_dict(self) -> dict[str, Any]:
        return {"after_probes": self.after_probes}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.after_probes = state["after_probes"]
