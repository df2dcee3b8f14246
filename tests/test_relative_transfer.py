"""RelativeTransferHook: lockstep scratch SAC, reference mode, checkpoint round trip."""

from __future__ import annotations

from pathlib import Path

import pytest
import torch
from hydra import compose, initialize_config_dir

from aptrl_torchrl.trainers.hooks import MetricsTable
from aptrl_torchrl.trainers.off_policy import build_learner, build_sac_loss
from aptrl_torchrl.trainers.relative_transfer import RelativeTransferHook

ROOT = Path(__file__).resolve().parents[1]
TINY = [
    "model.hidden=[16,16]",
    "collector.total_frames=300",
    "collector.frames_per_batch=50",
    "collector.init_random_frames=100",
    "buffer.batch_size=16",
    "eval.interval=100",
    "eval.episodes=1",
    "eval.max_steps=50",
    "progress_bar=false",
]


@pytest.fixture
def cfg():
    with initialize_config_dir(str(ROOT / "trainers" / "config"), version_base=None):
        return compose("sac", TINY)


def learner(cfg, run_dir: Path, seed: int):
    return build_learner(cfg, run_dir, lambda env: build_sac_loss(cfg, env), "sac", seed=seed)


def live_run(cfg, run_dir: Path):
    main, scratch = learner(cfg, run_dir, 0), learner(cfg, run_dir / "scratch", 1)
    main.evaluation.register(main.trainer)
    hook = RelativeTransferHook.live(main.evaluation, scratch, run_dir, threshold=-5.0)
    hook.register(main.trainer)
    main.trainer.train()
    return main, scratch, hook


def test_live_learners_end_at_equal_frames_and_updates(cfg, tmp_path):
    main, scratch, hook = live_run(cfg, tmp_path)
    assert main.trainer.collected_frames == scratch.trainer.collected_frames == 300
    assert main.trainer._optim_count == scratch.trainer._optim_count == 250
    main_rows, scratch_rows = main.evaluation.table.rows(), scratch.evaluation.table.rows()
    assert [r["frames"] for r in main_rows] == [r["frames"] for r in scratch_rows]
    tau_rows = MetricsTable(tmp_path / "tau.csv").rows()
    assert [r["frames"] for r in tau_rows] == [r["frames"] for r in main_rows]
    last = tau_rows[-1]
    assert last["tau_return"] == pytest.approx(
        main_rows[-1]["eval_return"] - scratch_rows[-1]["eval_return"]
    )
    assert last["baseline_return"] == pytest.approx(scratch_rows[-1]["eval_return"])
    assert hook.summary()["tau_return"] == pytest.approx(last["tau_return"])
    # different training seeds: different weights
    a = main.loss.actor_network_params.flatten_keys()
    b = scratch.loss.actor_network_params.flatten_keys()
    assert any(not torch.equal(a[k], b[k]) for k in a.keys())


def test_state_dict_round_trip_resumes_the_scratch_learner(cfg, tmp_path):
    main, scratch, hook = live_run(cfg, tmp_path / "a")
    state = hook.state_dict()
    fresh_main = learner(cfg, tmp_path / "b", 0)
    fresh_scratch = learner(cfg, tmp_path / "b" / "scratch", 5)
    resumed = RelativeTransferHook.live(fresh_main.evaluation, fresh_scratch, tmp_path / "b")
    resumed.load_state_dict(state)
    assert fresh_scratch.trainer.collected_frames == 300
    assert fresh_scratch.trainer._optim_count == 250
    assert len(fresh_scratch.buffer) == len(scratch.buffer) == 300
    old = scratch.loss.state_dict()
    for key, value in fresh_scratch.loss.state_dict().items():
        torch.testing.assert_close(value, old[key])
    resumed.advance()  # it goes on from where it stopped
    assert fresh_scratch.trainer.collected_frames == 350
    assert fresh_scratch.trainer._optim_count == 300


def test_reference_mode_reads_a_finished_run(cfg, tmp_path):
    _, scratch, _ = live_run(cfg, tmp_path / "live")
    main = learner(cfg, tmp_path / "ref", 2)
    main.evaluation.register(main.trainer)
    hook = RelativeTransferHook.reference(
        main.evaluation, tmp_path / "live" / "scratch", tmp_path / "ref"
    )
    hook.register(main.trainer)
    main.trainer.train()
    rows = MetricsTable(tmp_path / "ref" / "tau.csv").rows()
    base = scratch.evaluation.table.rows()
    mine = main.evaluation.table.rows()
    assert rows[-1]["tau_return"] == pytest.approx(
        mine[-1]["eval_return"] - base[-1]["eval_return"]
    )
    with pytest.raises(FileNotFoundError):
        RelativeTransferHook.reference(main.evaluation, tmp_path / "nothing", tmp_path)
