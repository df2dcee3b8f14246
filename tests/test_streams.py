"""`streams.stream_seed`: each random stream of a run has its own seed."""

from __future__ import annotations

import pytest

from aptrl_torchrl.run.streams import STREAMS, stream_seed


def test_every_stream_of_every_run_gets_its_own_seed_and_keeps_it():
    seeds = {(run, s): stream_seed(run, s) for run in range(5) for s in STREAMS}
    assert len(set(seeds.values())) == len(seeds)  # no two streams, of one run or two, share
    assert stream_seed(3, "env") == seeds[3, "env"]  # a function of (run seed, stream) only
    assert all(0 <= seed < 2**63 for seed in seeds.values())  # torch's manual_seed range
    with pytest.raises(ValueError, match="stream must be one of"):
        stream_seed(0, "evaluation")
