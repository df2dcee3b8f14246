"""tau against scratch SAC: a sibling run in the Driver, a finished reference run, and the
torchrl-native `RelativeTransferHook` on a plain `torchrl.trainers.Trainer`."""

from __future__ import annotations

import math

import pytest
from test_driver import SAC, TASK, sac_run, settings
from torchrl.collectors import Collector
from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer
from torchrl.objectives import SoftUpdate

from aptrl_torchrl import make_env
from aptrl_torchrl.analysis.relative_transfer import TauOptions, relative_transfer_row
from aptrl_torchrl.run import (
    Driver,
    EvaluationHook,
    RelativeTransferHook,
    build_apt_loss,
    make_updater,
)
from aptrl_torchrl.run.evaluation import Evaluator
from aptrl_torchrl.run.metrics import MetricsTable


def test_tau_row_subtracts_the_baseline_at_the_runs_last_frame():
    rows = [{"frames": 0.0, "eval_return": 1.0}, {"frames": 100.0, "eval_return": 5.0}]
    base = [{"frames": 0.0, "eval_return": 0.0}, {"frames": 200.0, "eval_return": 4.0}]
    row = relative_transfer_row(rows, base, TauOptions(threshold=3.0))
    assert row["baseline_return"] == pytest.approx(2.0)  # interpolated at 100 frames
    assert row["tau_return"] == pytest.approx(3.0)
    assert row["tau_auc"] == pytest.approx(3.0 - 1.0)  # mean returns over [0, 100]
    # the run reaches 3 at its eval at 100 frames; the baseline never does within [0, 100]
    assert row["tau_n_threshold"] == -math.inf
    assert math.isnan(relative_transfer_row(rows, base)["tau_n_threshold"])  # no threshold


def test_sibling_runs_give_tau_at_every_evaluation(tmp_path):
    main, scratch = sac_run(tmp_path, 0), sac_run(tmp_path / "scratch", 1000)
    hook = RelativeTransferHook.sibling(main, scratch)
    driver = Driver([make_updater([main]), make_updater([scratch], fast=False)], [hook], False)
    main_result, _ = driver.train()
    main_rows, scratch_rows = main.rows(), scratch.rows()
    assert [r["frames"] for r in main_rows] == [r["frames"] for r in scratch_rows]
    assert main_rows[-1]["updates"] == scratch_rows[-1]["updates"] == 200
    tau_rows = MetricsTable(tmp_path / "tau.csv").rows()
    assert [r["frames"] for r in tau_rows] == [r["frames"] for r in main_rows]
    assert tau_rows[-1]["tau_return"] == pytest.approx(
        main_rows[-1]["eval_return"] - scratch_rows[-1]["eval_return"]
    )
    assert main_result.summary["tau_return"] == pytest.approx(tau_rows[-1]["tau_return"])


def test_reference_mode_reads_a_finished_run(tmp_path):
    baseline = sac_run(tmp_path / "baseline", 5)
    Driver([make_updater([baseline])], progress_bar=False).train()
    main = sac_run(tmp_path / "main", 2)
    hook = RelativeTransferHook.reference(main, tmp_path / "baseline")
    Driver([make_updater([main])], [hook], progress_bar=False).train()
    rows = MetricsTable(tmp_path / "main" / "tau.csv").rows()
    assert rows[-1]["tau_return"] == pytest.approx(
        main.rows()[-1]["eval_return"] - baseline.rows()[-1]["eval_return"]
    )
    with pytest.raises(FileNotFoundError):
        RelativeTransferHook.reference(main, tmp_path / "nothing")


def test_apt_loss_in_a_plain_torchrl_trainer_with_live_tau(tmp_path):
    """`APTLoss` trains in torchrl's own `Trainer`; the tau hook steps a scratch-SAC `Run` in
    lockstep (same frames and updates) and writes tau at every evaluation."""
    from helpers import apt_trainer, untrained_halfcheetah_checkpoint

    source, *_ = untrained_halfcheetah_checkpoint(tmp_path / "source.pt")
    env = make_env(TASK, seed=0)
    loss, actor = build_apt_loss(env, source, SAC)
    buffer = TensorDictReplayBuffer(storage=LazyTensorStorage(1000), batch_size=16)
    collector = Collector(env, actor, frames_per_batch=50, total_frames=250, init_random_frames=100)
    trainer = apt_trainer(collector, loss, 250, 50, buffer)
    target_update = SoftUpdate(loss, tau=0.005)
    trainer.register_op("post_optim", target_update.step)
    s = settings(0)
    evaluator = Evaluator(
        make_env(TASK, seed=s.eval.seed), actor, MetricsTable(tmp_path / "metrics.csv"), s.eval
    )
    evaluation = EvaluationHook(evaluator, s.eval.interval)
    evaluation.register(trainer)
    scratch = sac_run(tmp_path / "scratch", 1000)
    hook = RelativeTransferHook.live(evaluation, scratch, tmp_path)
    hook.register(trainer)
    trainer.train()
    assert scratch.frames == trainer.collected_frames == 250
    assert scratch.updates == trainer._optim_count == 150 + 50  # scratch starts at its warm-up
    main_rows = evaluation.table.rows()
    assert evaluation.updates == trainer._optim_count  # the hook's own count of steps
    tau_rows = MetricsTable(tmp_path / "tau.csv").rows()
    assert [r["frames"] for r in tau_rows] == [r["frames"] for r in main_rows]
    assert tau_rows[-1]["tau_return"] == pytest.approx(
        main_rows[-1]["eval_return"] - scratch.rows()[-1]["eval_return"]
    )
