"""A run's random streams, each seeded from the run seed through its own branch of a
`numpy.random.SeedSequence`, so that no two streams of a run (or of two runs) share a seed."""

from __future__ import annotations

import numpy as np

# every random stream of a run: the training env, the network initialisation, the replay
# buffer's sampling, the warm-up actions and exploration noise, torch's global RNG while the
# run's torchrl modules sample, the fast path's minibatches and its actors' noise, and
# REPAINT's source-collection env
STREAMS = ("env", "init", "buffer", "acting", "torch", "minibatch", "noise", "source_env")


def stream_seed(seed: int, stream: str) -> int:
    """The seed of `stream` (one of `STREAMS`) of the run seeded with `seed`: a 63-bit
    integer from the SeedSequence of `seed`, spawn key (the stream's index,)."""
    if stream not in STREAMS:
        raise ValueError(f"stream must be one of {STREAMS}, got {stream!r}.")
    words = np.random.SeedSequence(seed, spawn_key=(STREAMS.index(stream),)).generate_state(
        2, np.uint32
    )
    return int(words[0]) << 31 | int(words[1]) >> 1
