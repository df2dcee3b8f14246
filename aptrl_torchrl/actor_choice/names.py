"""The names of a run's actors: ``target`` (pi_phi), ``source`` (source 0, mu_psi),
``source<i>`` (source i > 0) and ``random`` (the warm-up's uniform actions)."""

from __future__ import annotations

from ..objectives.apt_loss import source_name  # source i's name, as its parameters have it

__all__ = ["source_index", "source_name"]


def source_index(actor: str) -> int | None:
    """The source index of a name of `source_name`; None for ``target`` and ``random``."""
    if actor in ("target", "random"):
        return None
    return 0 if actor == "source" else int(actor.removeprefix("source"))
