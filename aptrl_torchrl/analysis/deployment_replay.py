"""Deployment rules replayed on an APT-RL run's logged evaluations.

Which actor a run deploys (`ActorChoice.deployed`) changes what it evaluates as `eval_return`
and saves, never what it trains on, and every evaluation row
logs both actors' returns (`target_eval_return`, `source_eval_return`) and the last whole
training episode's return of each (`train_return_source`, `train_return_target`). So a rule
that reads only those can be replayed exactly on finished runs (docs/design.md section 22).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from aptrl_torchrl.analysis.measures import Curve, area_under_curve

REPLAYED_COLUMNS = (
    "deployed_source",
    "source_eval_return",
    "target_eval_return",
    "train_return_source",
    "train_return_target",
)


def replayed_returns(metrics: pd.DataFrame) -> pd.DataFrame:
    """Per evaluation row, the evaluation return each rule hands the user:

    - ``logged``: the run's own pick (`deployed_source`);
    - ``last_episode``: the source while its last whole training episode returned at least the
      target actor's (or the target actor has none), else the target actor;
    - ``better_actor``: the better of the two evaluations (uses evaluations: a bound no rule
      from training data reaches);
    - ``source``, ``target``: always that actor.
    """
    missing = [c for c in REPLAYED_COLUMNS if c not in metrics.columns]
    if missing:
        raise ValueError(f"metrics lack {missing}: a run of APT-RL with one source is needed.")
    source, target = metrics["source_eval_return"], metrics["target_eval_return"]
    by_source, by_target = metrics["train_return_source"], metrics["train_return_target"]
    source_wins = by_target.isna() | (by_source >= by_target)
    return pd.DataFrame(
        {
            "frames": metrics["frames"],
            "logged": np.where(metrics["deployed_source"] == 1, source, target),
            "last_episode": np.where(source_wins, source, target),
            "better_actor": np.maximum(source, target),
            "source": source,
            "target": target,
        }
    )


def replay_cell(folder: Path) -> pd.DataFrame:
    """One row per seed of a results cell (`<cell>/seed*/metrics.csv`): each rule's mean
    evaluation return over the run's evaluations, frame 0 included."""
    rows = {}
    for metrics in sorted(folder.glob("seed*/metrics.csv")):
        replayed = replayed_returns(pd.read_csv(metrics)).drop(columns="frames")
        rows[metrics.parent.name] = replayed.mean()
    if not rows:
        raise FileNotFoundError(f"no seed*/metrics.csv under {folder}.")
    return pd.DataFrame(rows).T


def better_actor_returns(metrics: pd.DataFrame) -> pd.Series:
    """Per evaluation row, the better of the run's actors' returns (the target actor and
    every source): what deploying with hindsight would give (evaluations only measure)."""
    columns = [c for c in metrics.columns if c.startswith("source") and c.endswith("_eval_return")]
    return metrics[["target_eval_return", *columns]].max(axis=1)


def deployment_shortfall(metrics: pd.DataFrame) -> dict[str, float]:
    """The better actor's AUC after frame 0 (`better_actor_returns`), the deployed policy's
    (`eval_return`), their difference (the shortfall, also as a share of the former), the
    evaluations after frame 0 that deployed a worse actor, and the target actor's own AUC and
    last return (whether pi_phi learned to act alone); the AUC as the report's
    (`measures.area_under_curve`)."""
    after = metrics[metrics["frames"] > 0]
    frames = after["frames"].to_numpy(dtype=float)
    best = better_actor_returns(after)
    better = area_under_curve(Curve(frames, best.to_numpy(dtype=float)))
    deployed = area_under_curve(Curve(frames, after["eval_return"].to_numpy(dtype=float)))
    worse = int((after["eval_return"] < best).sum())
    target = after["target_eval_return"].to_numpy(dtype=float)
    share = (better - deployed) / abs(better) if better else float("nan")
    return {
        "better_auc": better,
        "deployed_auc": deployed,
        "shortfall": better - deployed,
        "shortfall_share": share,
        "worse_deployed": worse,
        "evaluations": len(after),
        "target_auc": area_under_curve(Curve(frames, target)),
        "target_last": float(target[-1]),
    }
