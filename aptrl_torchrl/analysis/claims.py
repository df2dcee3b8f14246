"""The paper's six experimental claims, each judged on an experiment's results: reproduced,
not reproduced, or inconclusive at this budget, with the numbers behind the verdict.

Comparisons use the difference of two algorithms' seed means with a two-sample bootstrap 95%
CI (`difference_band`): "better" when the CI lies above 0, "worse" when it lies below 0, "not
worse" when it reaches 0 and its lower end lies above -`MARGIN` times the baseline's mean
|AUC| (the equivalence margin of "at least as good"), "tie" otherwise. Beta's course (claim 5)
is judged per seed with bootstrap CIs over the seeds.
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
MARGIN = 0.1  # "at least as good": the CI's lower end above -10% of the baseline's mean |AUC|
BETA_DROP = 0.05  # claim 5's early drop: beta's early minimum at least 5% below its first value
BETA_NEAR_ONE = (0.8, 1.25)  # claim 5's "near 1"


@dataclass(frozen=True)
class Claim:
    number: int
    text: str
    verdict: str
    evidence: str
    decisive: str = ""  # the one comparison that decides the verdict, for tables

    def line(self) -> str:
        return f"{self.number}. **{self.text}**: {self.verdict}. {self.evidence}"


@dataclass(frozen=True)
class Difference(Estimate):
    """mean(algorithm) - mean(base) with its CI, and the equivalence margin it is judged by."""

    margin: float = 0.0


def difference(
    results: ExperimentResults, task: str, algorithm: str, base: str, measure: str = "auc"
) -> Difference | None:
    """mean(algorithm) - mean(base) of a per-run measure (final or auc) on `task`, with CI and
    the margin `MARGIN` * |mean(base)|."""
    cells = set(results.algorithms(task))
    if algorithm not in cells or base not in cells:
        return None
    a = results.scores(measure, algorithm, [task])
    b = results.scores(measure, base, [task])
    mean, low, high = difference_band(a, b)
    margin = MARGIN * abs(float(np.mean(b)))
    return Difference(float(mean[0]), float(low[0]), float(high[0]), margin)


def outcome(estimate: Estimate) -> str:
    """better (CI above 0), worse (CI below 0), not worse (CI reaches 0, lower end above
    -margin) or tie."""
    if estimate.low > 0:
        return "better"
    if estimate.high < 0:
        return "worse"
    if estimate.low > -getattr(estimate, "margin", 0.0):
        return "not worse"
    return "tie"


def _describe(pairs: Sequence[tuple[str, Estimate]]) -> str:
    return "; ".join(f"{name}: {e.format()} ({outcome(e)})" for name, e in pairs)


def _weakest(pairs: Sequence[tuple[str, Estimate]]) -> str:
    """The comparison of the lowest CI end: what decides an "at least as good everywhere"."""
    name, estimate = min(pairs, key=lambda pair: pair[1].low)
    return f"{name}: {estimate.format()} ({outcome(estimate)})"


def claim_beats_scratch(
    results: ExperimentResults, tasks: Sequence[str], planned: Sequence[str] = (), apt: str = "apt"
) -> Claim:
    """Not reproduced once a target is worse; reproduced when every target is better or not
    worse (within the margin) and every planned target ran; inconclusive otherwise."""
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
    elif all(o in ("better", "not worse") for o in outcomes):
        verdict = REPRODUCED
    else:
        verdict = INCONCLUSIVE
    evidence = (
        f"AUC difference APT-RL - SAC [95% CI] (not worse: lower end above -{MARGIN:.0%} of "
        "SAC's mean |AUC|): " + _describe(pairs)
    )
    finals = [(t, difference(results, t, apt, "sac", "final")) for t, _ in pairs]
    evidence += "; final-return difference: " + _describe(finals)
    if missing:
        evidence += f". Not run yet: {', '.join(missing)}"
    decisive = _weakest(pairs) + (f"; not run yet: {', '.join(missing)}" if missing else "")
    return Claim(1, text, verdict, evidence, decisive)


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
    evidence = "AUC difference APT-RL - REPAINT: " + _describe(pairs)
    return Claim(2, text, verdict, evidence, _weakest(pairs))


def similarity_order(similarity: pd.DataFrame | None, tasks: Sequence[str]) -> list[str]:
    """`tasks` from the most to the least similar: by the mean measured Xi^P where a
    similarity table covers them (column `task`), else by their level names (T1 first)."""
    if similarity is not None and set(tasks) <= set(similarity["task"]):
        means = similarity.groupby("task")["xi_p"].mean()
        return sorted(tasks, key=lambda t: means[t])
    return sorted(tasks, key=lambda t: t.rsplit("/", 1)[-1])


def similarity_basis(similarity: pd.DataFrame | None, tasks: Sequence[str]) -> str:
    """What `similarity_order` ordered `tasks` by, for a claim's evidence."""
    covered = similarity is not None and set(tasks) <= set(similarity["task"])
    return "measured Xi^P" if covered else "level name"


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
    basis = similarity_basis(similarity, tasks)
    evidence = f"Most similar ({basis}): {order[0]}. AUC difference fine-tuning - APT-RL: "
    deciding = (
        pairs[0] if first != "better" or not rest else max(pairs[1:], key=lambda p: p[1].high)
    )
    decisive = f"fine-tuning - APT-RL, {_describe([deciding])}"
    return Claim(3, text, verdict, evidence + _describe(pairs), decisive)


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
    basis = similarity_basis(similarity, tasks)
    evidence = (
        f"Similarity order ({basis}): {', '.join(order)}; tau_auc order: {', '.join(by_tau)} "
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
    a, b, weakest = min(gaps, key=lambda gap: gap[2].low)
    decisive = f"Spearman {rho:+.2f}; weakest gap {a} - {b}: {weakest.format()}"
    return Claim(4, text, verdict, evidence, decisive)


def seed_mean(values: np.ndarray, reps: int = REPS, seed: int = 0) -> Estimate:
    """The mean of per-seed values with a bootstrap 95% CI over the seeds."""
    point, low, high = contrast_band([np.asarray(values, dtype=float)], [1.0], reps, seed)
    return Estimate(float(point), float(low), float(high))


def claim_beta(results: ExperimentResults, family: Sequence[str], apt: str = "apt") -> Claim:
    """On the targets of one kind (`family`, HalfCheetah's damping targets in the paper,
    which expects beta to fall on an adversarial one), per seed: the early drop
    1 - min(first half of beta_t) / first beta_t and the late level, the mean of the last
    three logged beta_t. A target drops when the drop's CI lies above `BETA_DROP` (refuted
    when below), settles when the level's CI lies inside `BETA_NEAR_ONE` (refuted when
    outside). Reproduced when every target drops and settles, not reproduced when any
    target refutes either."""
    text = "beta drops early and settles near 1"
    low_one, high_one = BETA_NEAR_ONE
    rows, refuted, confirmed = [], False, True
    refuting, undecided = [], []  # the rows that refute the claim, or leave it open
    for task in family:
        if apt not in results.algorithms(task):
            continue
        _, beta = results.curve_matrix(task, apt, "beta")
        beta = beta[:, ~np.isnan(beta).any(axis=0)]  # the rows before any update log none
        if beta.shape[1] < 3:
            continue
        half = max(beta.shape[1] // 2, 1)
        drop = seed_mean(1.0 - beta[:, :half].min(axis=1) / beta[:, 0])
        level = seed_mean(beta[:, -3:].mean(axis=1))
        drops, no_drop = drop.low > BETA_DROP, drop.high < BETA_DROP
        settles = low_one <= level.low and level.high <= high_one
        away = level.high < low_one or level.low > high_one
        refuted |= no_drop or away
        confirmed &= drops and settles
        rows.append(f"{task}: early drop {drop.format(2)}, late level {level.format(2)}")
        if no_drop or away:
            refuting.append(rows[-1])
        elif not (drops and settles):
            undecided.append(rows[-1])
    if not rows:
        return Claim(5, text, INCONCLUSIVE, "No APT-RL run of the family logged beta_t thrice.")
    verdict = NOT_REPRODUCED if refuted else REPRODUCED if confirmed else INCONCLUSIVE
    evidence = (
        f"Seed means [95% CI] on the family's targets (drop: 1 - early min / first, needs > "
        f"{BETA_DROP:g}; level: mean of the last three, needs [{low_one:g}, {high_one:g}]): "
    )
    decisive = (refuting or undecided or rows)[0]
    return Claim(5, text, verdict, evidence + "; ".join(rows), decisive)


def claim_fixed_beta(
    results: ExperimentResults,
    family: Sequence[str],
    similarity: pd.DataFrame | None = None,
    apt: str = "apt",
) -> Claim:
    """Judged on the least similar target of `family`, where the paper ablates beta."""
    text = "APT-RL beats fixed beta, except near beta = 1 on HalfCheetah"
    if apt != "apt":  # the `apt_beta*` cells are the default with a fixed beta
        return Claim(
            6,
            text,
            INCONCLUSIVE,
            f"The fixed-beta runs share the default's settings, "
            f"not {apt}'s, so they differ from it in more than beta.",
        )
    ran = [t for t in family if apt in results.algorithms(t)]
    if not ran:
        return Claim(6, text, INCONCLUSIVE, "No APT-RL run on the family's targets.")
    least = similarity_order(similarity, ran)[-1]
    pairs, far = [], []
    for task in [least]:
        for algorithm in results.algorithms(task):
            if not algorithm.startswith("apt_beta"):
                continue
            estimate = difference(results, task, apt, algorithm)
            beta = float(algorithm.removeprefix("apt_beta"))
            pairs.append((f"{task} beta={beta:g}", estimate))
            if abs(np.log(beta)) > np.log(1.5):
                far.append(outcome(estimate))
    if not far:
        return Claim(
            6,
            text,
            INCONCLUSIVE,
            f"No fixed-beta runs away from beta = 1 on {least}, the least similar target.",
        )
    verdict = (
        REPRODUCED if set(far) == {"better"} else NOT_REPRODUCED if "worse" in far else INCONCLUSIVE
    )
    evidence = "AUC difference APT-RL - fixed beta: " + _describe(pairs)
    return Claim(6, text, verdict, evidence, _weakest(pairs))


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
        claim_beta(results, family, apt),
        claim_fixed_beta(results, family, similarity, apt),
    ]
