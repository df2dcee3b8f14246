"""`replayed_returns`: deployment rules replayed on logged evaluation rows."""

from __future__ import annotations

import math

import pandas as pd
import pytest

from aptrl_torchrl.analysis.deployment_replay import replay_cell, replayed_returns


def rows() -> pd.DataFrame:
    return pd.DataFrame(
        {
            "frames": [0, 5000, 10000],
            "deployed_source": [1.0, 1.0, 0.0],
            "source_eval_return": [2000.0, 500.0, 3000.0],
            "target_eval_return": [100.0, 2500.0, 40.0],
            "train_return_source": [math.nan, 300.0, 900.0],
            "train_return_target": [math.nan, 800.0, 200.0],
        }
    )


def test_each_rule_hands_the_actor_it_picks():
    replayed = replayed_returns(rows())
    assert replayed["logged"].tolist() == [2000, 500, 40]
    # no target return yet: the source; then the larger last training return
    assert replayed["last_episode"].tolist() == [2000, 2500, 3000]
    assert replayed["better_actor"].tolist() == [2000, 2500, 3000]
    assert replayed["target"].tolist() == [100, 2500, 40]


def test_a_cell_gives_one_row_per_seed_and_needs_apt_columns(tmp_path):
    for seed, shift in ((1, 0.0), (2, 30.0)):
        (tmp_path / f"seed{seed}").mkdir()
        table = rows()
        table["source_eval_return"] += shift
        table.to_csv(tmp_path / f"seed{seed}" / "metrics.csv", index=False)
    cell = replay_cell(tmp_path)
    assert list(cell.index) == ["seed1", "seed2"]
    assert cell.loc["seed1", "logged"] == pytest.approx((2000 + 500 + 40) / 3)
    assert cell.loc["seed2", "source"] - cell.loc["seed1", "source"] == pytest.approx(30)
    rows().drop(columns="deployed_source").to_csv(tmp_path / "seed1" / "metrics.csv")
    with pytest.raises(ValueError, match="deployed_source"):
        replay_cell(tmp_path)
    with pytest.raises(FileNotFoundError):
        replay_cell(tmp_path / "none")


def test_the_shortfall_is_the_better_actors_auc_less_the_deployed_ones_after_frame_0():
    """Frames 0, 10, 20: the better actor 5 then 8 (frame 0 dropped), the deployed 5 then 4:
    trapezoid AUCs 6.5 and 4.5, a shortfall of 2 (2/6.5), one evaluation deploying worse;
    the target actor alone 5 then 8: its AUC 6.5, its last return 8."""
    from aptrl_torchrl.analysis.deployment_replay import deployment_shortfall

    metrics = pd.DataFrame(
        {
            "frames": [0, 10, 20],
            "eval_return": [100.0, 5.0, 4.0],
            "target_eval_return": [0.0, 5.0, 8.0],
            "source_eval_return": [100.0, 3.0, 4.0],
        }
    )
    out = deployment_shortfall(metrics)
    assert (out["better_auc"], out["deployed_auc"], out["shortfall"]) == (6.5, 4.5, 2.0)
    assert out["shortfall_share"] == pytest.approx(2 / 6.5)
    assert (out["worse_deployed"], out["evaluations"]) == (1, 2)
    assert (out["target_auc"], out["target_last"]) == (6.5, 8.0)
