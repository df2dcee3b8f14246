"""The paper's six experimental claims, each judged on an experiment's results: reproduced,
not reproduced, or inconclusive at this budget, with the numbers behind the verdict.

Comparisons use the difference of two algorithms' seed means with a two-sample bootstrap 95%
CI (`difference_band`): "better" when the CI lies above 0, "worse" below, "tie" otherwise.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import stats

from aptrl_torchrl.analysis.experiment_results import ExperimentResults
from aptrl_torchrl.analysis.statistics import REPS, Estimate, contrast_band, difference_band

REPRODUCED, NOT_REPRODUCED, INCONCLUSIVE = "reproduced", "not reproduced", "inconclusive"


@dataclass(frozen=True)
class Claim:
    number: int
    text: str
    verdict: str
    evidence: str

    def line(self) -> str:
        return f"{self.number}. **{self.text}**: {self.verdict}. {self.evidence}"


def difference(
    results: ExperimentResults, task: str, algorithm: str, base: str, measure: str = "auc"
) -> Estimate | None:
    """mean(algorithm) - mean(base) of a per-run measure (final or auc) on `task`, with CI."""
    cells = set(results.algorithms(task))
    if algorithm not in cells or base not in cells:
        return None
    a = results.scores(measure, algorithm, [task])
    b = results.scores(measure, base, [task])
    mean, low, high = difference_band(a, b)
    return Estimate(float(mean[0]), float(low[0]), float(high[0]))


def outcome(estimate: Estimate) -> str:
    return "better" if estimate.low > 0 else "worse" if estimate.high < 0 else "tie"


def _describe(pairs: Sequence[tuple[str, Estimate]]) -> str:
    return "; ".join(f"{name}: {e.format()} ({outcome(e)})" for name, e in pairs)


def claim_beats_scratch(
    results: ExperimentResults, tasks: Sequence[str], planned: Sequence[str] = (), apt: str = "apt"
) -> Claim:
    """Not reproduced once a target is worse; reproduced when no target is worse and every
    planned target ran; inconclusive otherwise."""
    text = "APT-RL >= SAC on every target, the adversarial one included"
    pairs = [(t, d) for t in tasks if (d := difference(results, t, apt, "sac")) is not None]
    if not pairs:
        return Claim(1, text, INCONCLUSIVE, "No target has both APT-RL and SAC runs.")
    missing = [t for t in planned if t not in {t for t, _ in pairs}]
    outcomes = [outcome(e) for _, e in pairs]
    if "worse" in outcomes:
        verdict = NOT_REPRODUCED
    elif missing:
        verdict = INCONCLUSIVE
    elif all(o == "better" or e.point >= 0 for o, (_, e) in zip(outcomes, pairs, strict=True)):
        verdict = REPRODUCED
    else:
        verdict = INCONCLUSIVE
    evidence = "AUC difference APT-RL - SAC [95% CI]: " + _describe(pairs)
    finals = [(t, difference(results, t, apt, "sac", "final")) for t, _ in pairs]
    evidence += "; final-return difference: " + _describe(finals)
    if missing:
        evidence += f". Not run yet: {', '.join(missing)}"
    return Claim(1, text, verdict, evidence)


def claim_beats_repaint(
    results: ExperimentResults, tasks: Sequence[str], apt: str = "apt"
) -> Claim:
    text = "APT-RL beats REPAINT"
    pairs = [(t, d) for t in tasks if (d := difference(results, t, apt, "repaint")) is not None]
    if not pairs:
        return Claim(2, text, INCONCLUSIVE, "No target has both APT-RL and REPAINT runs.")
    outcomes = {outcome(e) for _, e in pairs}
    verdict = (
        REPRODUCED
        if outcomes == {"better"}
        else NOT_REPRODUCED
        if "worse" in outcomes
        else INCONCLUSIVE
    )
    return Claim(2, text, verdict, "AUC difference APT-RL - REPAINT: " + _describe(pairs))


def similarity_order(similarity: pd.DataFrame | None, tasks: Sequence[str]) -> list[str]:
    """`tasks` from the most to the least similar: by the mean measured Xi^P where a
    similarity table covers them (column `task`), else by their level names (T1 first)."""
    if similarity is not None and set(tasks) <= set(similarity["task"]):
        means = similarity.groupby("task")["xi_p"].mean()
        return sorted(tasks, key=lambda t: means[t])
    return sorted(tasks, key=lambda t: t.rsplit("/", 1)[-1])


def claim_finetuning(
    results: ExperimentResults,
    family: Sequence[str],
    similarity: pd.DataFrame | None,
    apt: str = "apt",
) -> Claim:
    text = "Fine-tuning wins on the most similar target and loses elsewhere"
    tasks = [t for t in family if {"finetune", apt} <= set(results.algorithms(t))]
    if len(tasks) < 2:
        return Claim(3, text, INCONCLUSIVE, "Fewer than two targets have fine-tuning and APT-RL.")
    order = similarity_order(similarity, tasks)
    pairs = [(t, difference(results, t, "finetune", apt)) for t in order]
    first, rest = outcome(pairs[0][1]), [outcome(e) for _, e in pairs[1:]]
    if first == "better" and all(o == "worse" for o in rest):
        verdict = REPRODUCED
    elif first == "worse" or any(o == "better" for o in rest):
        verdict = NOT_REPRODUCED
    else:
        verdict = INCONCLUSIVE
    return Claim(
        3,
        text,
        verdict,
        f"Most similar: {order[0]}. AUC difference fine-tuning - APT-RL: " + _describe(pairs),
    )


def tau_gap(
    results: ExperimentResults,
    first: str,
    second: str,
    reps: int = REPS,
    seed: int = 0,
    apt: str = "apt",
) -> Estimate:
    """tau_auc(first) - tau_auc(second), tau = mean(APT-RL) - mean(SAC), with a bootstrap CI
    that resamples the seeds of all four cells independently."""
    cells = [results.scores("auc", a, [t])[:, 0] for t in (first, second) for a in (apt, "sac")]
    point, low, high = contrast_band(cells, [1.0, -1.0, -1.0, 1.0], reps, seed)
    return Estimate(float(point), float(low), float(high))


def claim_tau_follows_similarity(
    results: ExperimentResults,
    family: Sequence[str],
    similarity: pd.DataFrame | None,
    apt: str = "apt",
) -> Claim:
    """Reproduced when tau_auc falls from each target to the next less similar one (each gap's
    CI above 0); not reproduced when the orders disagree overall (Spearman <= 0) or a gap's CI
    lies below 0."""
    text = "tau is higher for more similar targets, and agrees with the similarity ranking"
    tasks = [t for t in family if {"sac", apt} <= set(results.algorithms(t))]
    if len(tasks) < 3:
        return Claim(4, text, INCONCLUSIVE, "Fewer than three targets of one family ran.")
    order = similarity_order(similarity, tasks)
    taus = {t: difference(results, t, apt, "sac") for t in order}
    by_tau = sorted(order, key=lambda t: -taus[t].point)
    rho = stats.spearmanr(range(len(order)), [-taus[t].point for t in order]).statistic
    source = "measured Xi^P" if similarity is not None else "damping level"
    evidence = (
        f"Similarity order ({source}): {', '.join(order)}; tau_auc order: {', '.join(by_tau)} "
        f"(Spearman {rho:+.2f}); tau_auc: " + "; ".join(f"{t}: {taus[t].format()}" for t in order)
    )
    gaps = [(a, b, tau_gap(results, a, b, apt=apt)) for a, b in zip(order, order[1:], strict=False)]
    evidence += "; tau_auc gaps between neighbours in similarity: " + "; ".join(
        f"{a} - {b}: {g.format()}" for a, b, g in gaps
    )
    verdict = INCONCLUSIVE
    if rho <= 0 or any(outcome(g) == "worse" for _, _, g in gaps):
        verdict = NOT_REPRODUCED
    elif all(outcome(g) == "better" for _, _, g in gaps):
        verdict = REPRODUCED
    return Claim(4, text, verdict, evidence)


def claim_beta(results: ExperimentResults, tasks: Sequence[str], apt: str = "apt") -> Claim:
    """Drops early: the first logged beta_t is above the least beta_t of the first half.
    Settles near 1: the mean of the last three logged values is within [0.8, 1.25]."""
    text = "beta drops early and settles near 1"
    rows = []
    for task in tasks:
        if apt not in results.algorithms(task):
            continue
        _, beta = results.curve_matrix(task, apt, "beta")
        if beta.shape[1] < 3:
            continue
        mean = beta.mean(axis=0)
        first, low, last = mean[0], mean[: len(mean) // 2].min(), mean[-3:].mean()
        rows.append((task, first, low, last, low < 0.95 * first, 0.8 <= last <= 1.25))
    if not rows:
        return Claim(5, text, INCONCLUSIVE, "No APT-RL run logged beta_t at three evaluations.")
    drops, settles = all(r[4] for r in rows), all(r[5] for r in rows)
    verdict = (
        REPRODUCED
        if drops and settles
        else NOT_REPRODUCED
        if not settles and not any(r[5] for r in rows)
        else INCONCLUSIVE
    )
    evidence = "; ".join(
        f"{t}: first {f:.2f}, early min {m:.2f}, last {s:.2f}" for t, f, m, s, _, _ in rows
    )
    return Claim(5, text, verdict, "Mean beta_t over seeds: " + evidence)


def claim_fixed_beta(results: ExperimentResults, tasks: Sequence[str], apt: str = "apt") -> Claim:
    text = "APT-RL beats fixed beta, except near beta = 1 on HalfCheetah"
    if apt != "apt":  # the `apt_beta*` cells are the default with a fixed beta
        return Claim(
            6,
            text,
            INCONCLUSIVE,
            f"The fixed-beta runs share the default's settings, "
            f"not {apt}'s, so they differ from it in more than beta.",
        )
    pairs, far = [], []
    for task in tasks:
        for algorithm in results.algorithms(task):
            if not algorithm.startswith("apt_beta"):
                continue
            estimate = difference(results, task, apt, algorithm)
            beta = float(algorithm.removeprefix("apt_beta"))
            pairs.append((f"{task} beta={beta:g}", estimate))
            if abs(np.log(beta)) > np.log(1.5):
                far.append(outcome(estimate))
    if not far:
        return Claim(6, text, INCONCLUSIVE, "No fixed-beta runs away from beta = 1.")
    verdict = (
        REPRODUCED if set(far) == {"better"} else NOT_REPRODUCED if "worse" in far else INCONCLUSIVE
    )
    return Claim(6, text, verdict, "AUC difference APT-RL - fixed beta: " + _describe(pairs))


def judge_claims(
    results: ExperimentResults,
    family: Sequence[str],
    similarity: pd.DataFrame | None = None,
    planned: Sequence[str] = (),
    apt: str = "apt",
) -> list[Claim]:
    """All six claims for the APT-RL cells named `apt` (the default, or e.g. `apt_authors`);
    `family` is the targets of one kind (e.g. the damping targets), in the order of their
    levels, for claims 3 and 4; `planned`, the targets the experiment plans APT-RL on (claim
    1 needs them all)."""
    tasks = results.tasks
    return [
        claim_beats_scratch(results, tasks, planned, apt),
        claim_beats_repaint(results, tasks, apt),
        claim_finetuning(results, family, similarity, apt),
        claim_tau_follows_similarity(results, family, similarity, apt),
        claim_beta(results, tasks, apt),
        claim_fixed_beta(results, tasks, apt),
    ]
