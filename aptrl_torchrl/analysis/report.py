"""An experiment's reproduction report: `report.md` and its PNGs, from the results folder
that `trainers/sweep.py` fills (`<task>/<algorithm>/seed<k>/`, `experiment.yaml`, `jobs.csv`,
optionally `similarity/*.csv`)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from aptrl_torchrl.actor_choice import probed_candidates
from aptrl_torchrl.analysis.authors_logs import authors_log_section
from aptrl_torchrl.analysis.claims import MARGIN, difference, judge_claims, outcome
from aptrl_torchrl.analysis.deployment_replay import deployment_shortfall
from aptrl_torchrl.analysis.experiment_results import ExperimentResults
from aptrl_torchrl.analysis.multi_source import (
    multi_source_algorithms,
    multi_source_section,
    source_weights_figure,
)
from aptrl_torchrl.analysis.report_figures import (
    curves_figure,
    profile_figure,
    similarity_figure,
    tau_figure,
)
from aptrl_torchrl.analysis.statistics import (
    REPS,
    aggregate_estimates,
    ci_method,
    improvement_probability,
    performance_profiles,
)
from aptrl_torchrl.checkpoint import read_checkpoint, resolve_source

MIN_SEEDS_FOR_CI = 5
MAIN = ["sac", "apt", "apt_authors", "finetune", "zeroshot"]
APT_VARIANTS = ("apt", "apt_authors", "apt_beta0.5", "apt_beta1", "apt_beta2")


def source_return(task: str) -> float:
    """The shipped source's deterministic return on its own task (checkpoint metadata)."""
    return float(read_checkpoint(resolve_source(task))["metadata"]["eval_return"])


def _ordered(algorithms: Sequence[str]) -> list[str]:
    known = [a for a in MAIN if a in algorithms]
    return known + sorted(a for a in algorithms if a not in known)


def _mean_std(values: np.ndarray) -> str:
    std = values.std(ddof=1) if len(values) > 1 else 0.0
    return f"{values.mean():.0f} ± {std:.0f}"


def task_table(results: ExperimentResults, task: str) -> list[str]:
    """Final return and AUC per algorithm: mean ± std, IQM [CI], and the difference to SAC."""
    lines = [
        "| algorithm | seeds | frames | final return | final IQM [95% CI] | AUC | AUC IQM [95% CI]"
        " | tau_return vs SAC [95% CI] | tau_auc vs SAC [95% CI] |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for algorithm in _ordered(results.algorithms(task)):
        cells = []
        for measure in ("final", "auc"):
            values = results.scores(measure, algorithm, [task])[:, 0]
            seeds = len(results.seeds(task, algorithm))
            iqm = (
                aggregate_estimates({"x": values[:, None]})["x"].format()
                if seeds >= MIN_SEEDS_FOR_CI
                else "–"
            )
            cells += [_mean_std(values), iqm]
        taus = []
        for measure in ("final", "auc"):
            estimate = difference(results, task, algorithm, "sac", measure)
            taus.append("0" if algorithm == "sac" else estimate.format() if estimate else "–")
        seeds = results.seeds(task, algorithm)
        frames = int(
            results.runs[
                (results.runs.task == task) & (results.runs.algorithm == algorithm)
            ].frames.max()
        )
        lines.append(
            f"| {algorithm} | {len(seeds)} | {frames} | {cells[0]} | {cells[1]} | {cells[2]} "
            f"| {cells[3]} | {taus[0]} | {taus[1]} |"
        )
    return lines


def shared_tasks(results: ExperimentResults, algorithms: Sequence[str]) -> list[str]:
    """The tasks on which every one of `algorithms` ran."""
    return [t for t in results.tasks if set(algorithms) <= set(results.algorithms(t))]


def transfer_section(results: ExperimentResults) -> list[str]:
    """APT-RL's AUC against fine-tuning, the unchanged source and scratch SAC, target by
    target, each difference with its CI and outcome (`claims.outcome`)."""
    bases = ("finetune", "zeroshot", "sac")
    tasks = [t for t in results.tasks if "apt" in results.algorithms(t)]
    if not tasks:
        return []
    lines = [
        "## APT-RL against fine-tuning, the unchanged source and SAC",
        "",
        "AUC difference of the seed means, `apt` minus each baseline, with its 95% CI and the "
        f"outcome (not worse: the CI reaches 0 and its lower end is above -{MARGIN:.0%} of the "
        "baseline's mean |AUC|).",
        "",
        "| target | apt - fine-tuning | apt - zero-shot | apt - SAC |",
        "|---|---|---|---|",
    ]
    for task in tasks:
        cells = []
        for base in bases:
            d = difference(results, task, "apt", base)
            cells.append("–" if d is None else f"{d.format()} ({outcome(d)})")
        lines.append(f"| {task} | " + " | ".join(cells) + " |")
    return [*lines, ""]


def aggregate_section(results: ExperimentResults, folder: Path) -> list[str]:
    """IQM and mean of normalised scores over the tasks that all main algorithms share,
    probability of improvement of APT-RL, performance profiles."""
    tasks = shared_tasks(results, ["apt", "sac"])
    algorithms = [a for a in MAIN if all(a in results.algorithms(t) for t in tasks)]
    if not tasks:
        return []
    norms = {
        t: source_return(results.runs[results.runs.task == t].config_task.iloc[0]) for t in tasks
    }
    lines = [
        "## Aggregate over the targets",
        "",
        f"Targets: {', '.join(tasks)}. Scores are normalised by the shipped source's return on "
        "its own task (" + ", ".join(f"{t}: {v:.0f}" for t, v in norms.items()) + "), so 1.0 "
        "is the source's level at home. " + ci_method() + ".",
        "",
    ]
    lines += [
        f"The aggregate covers {', '.join(algorithms)} (the main comparison, run on every one "
        "of these targets); the per-target tables above have every algorithm.",
        "",
    ]
    lines += [
        "| algorithm | final IQM [95% CI] | final mean [95% CI] | AUC IQM [95% CI] "
        "| AUC mean [95% CI] |",
        "|---|---|---|---|---|",
    ]
    scores = {}
    for measure in ("final", "auc"):
        scores[measure] = {
            a: results.scores(measure, a, tasks) / np.array([norms[t] for t in tasks])
            for a in algorithms
        }
    estimates = {
        (m, agg): aggregate_estimates(scores[m], agg) for m in scores for agg in ("IQM", "mean")
    }
    for a in algorithms:
        row = [estimates[(m, agg)][a].format(2) for m in scores for agg in ("IQM", "mean")]
        lines.append(f"| {a} | " + " | ".join(row) + " |")
    lines += ["", "Probability of improvement P(X > Y) over runs, averaged over the targets:", ""]
    lines += ["| X | Y | final return | AUC |", "|---|---|---|---|"]
    for other in algorithms:
        if other == "apt":
            continue
        cells = [
            improvement_probability(scores[m]["apt"], scores[m][other]).format(2) for m in scores
        ]
        lines.append(f"| apt | {other} | {cells[0]} | {cells[1]} |")
    thresholds = np.linspace(-0.1, 1.2, 60)
    profiles, cis = performance_profiles(scores["auc"], thresholds)
    profile_figure(
        profiles,
        cis,
        thresholds,
        folder / "performance_profile.png",
        "normalised AUC x (1.0 = the source at home)",
    )
    lines += ["", "![performance profiles](performance_profile.png)", ""]
    return lines


def planned_tasks(folder: Path) -> list[str]:
    """The targets the experiment plans APT-RL on (`experiment.yaml`), if it says."""
    path = folder / "experiment.yaml"
    if not path.exists():
        return []
    spec = yaml.safe_load(path.read_text())
    return list(
        dict.fromkeys(t for b in spec["grid"] if "apt" in b["algorithms"] for t in b["tasks"])
    )


SEED_ROLES = {
    "selection": "selection seeds: they chose defaults, so verdicts on them are not held out",
    "held-out": "held-out seeds: they chose nothing; these are the verdicts",
}


def seeds_note(folder: Path) -> list[str]:
    """The experiment's seeds and their role (`seeds_role` in `experiment.yaml`), if it says."""
    path = folder / "experiment.yaml"
    spec = yaml.safe_load(path.read_text()) if path.exists() else {}
    role = SEED_ROLES.get(spec.get("seeds_role", ""))
    if role is None:
        return []
    return [f"**Seeds {', '.join(map(str, spec['seeds']))}** ({role}).", ""]


def describe_apt(folder: Path) -> str:
    """How the `apt` cells ran, from one run's `config.yaml`: the advantage form, the warm-up
    (source-acted frames, probes), the actor choice, the source's temperature where it is its
    own, and the source floor. The keys a config names are described; a finished cell is
    reproduced at the commit it records (results/README.md)."""
    configs = sorted(folder.glob("**/apt/seed*/config.yaml"))  # any depth of task name
    if not configs:
        return "none ran"
    cfg = yaml.safe_load(configs[0].read_text())
    loss, collector = cfg.get("loss", {}), cfg.get("collector", {})
    guard = ", return guard" if loss.get("return_guard") else ""
    temperature = ", the source's own temperature" if loss.get("source_alpha") == "own" else ""
    frames = collector.get("source_frames", 0)
    frames = collector.get("init_random_frames", 0) // 2 if frames is None else int(frames)
    probes, random_probe = collector.get("source_probe_frames"), collector.get("random_probe")
    sources = len(cfg["source"]) if isinstance(cfg.get("source"), list) else 1
    probed = "source" + (" and random actions" if random_probe else "")
    warmup = f"{frames} source-acted warm-up frames" + (
        f" ({probes}-frame probes per {probed}, then the best)"
        if probed_candidates(sources, frames, probes, bool(random_probe))
        else ""
    )
    if "choice" in cfg:
        choice = f"choice `{cfg['choice']['rule']}`"
    elif "behaviour" in collector or "deploy" in cfg:  # before the choice component
        choice = f"behaviour `{collector.get('behaviour')}`, deployed `{cfg.get('deploy')}`"
    else:  # before either option existed
        choice = "the target actor acting and deployed"
    return (
        f"advantage `{loss.get('advantage')}`{guard}, source critic "
        f"`{loss.get('source_critic')}`{temperature}, {warmup}, {choice}"
        + (", source floor" if cfg.get("source_floor") else "")
    )


def deployment_section(results: ExperimentResults) -> list[str]:
    """Per APT-RL cell (runs that log both actors): the deployment shortfall after frame 0,
    the better actor's AUC minus the deployed policy's, mean over seeds and as a share of the
    better actor's AUC, and the evaluations that deployed the worse actor
    (`deployment_replay.deployment_shortfall`)."""
    rows = []
    curves = results.curves
    if "target_eval_return" not in curves:
        return []
    for (task, algorithm), cell in curves.groupby(["task", "algorithm"], sort=True):
        runs = [run.dropna(axis=1, how="all") for _, run in cell.groupby("seed")]
        runs = [r for r in runs if "target_eval_return" in r and (r["frames"] > 0).any()]
        if runs:
            table = pd.DataFrame([deployment_shortfall(r) for r in runs])
            rows.append((task, algorithm, table))
    if not rows:
        return []
    lines = [
        "## Deployment: the better actor against the deployed one",
        "",
        "After frame 0, mean over seeds: the AUC of the better of the run's actors at each "
        "evaluation (hindsight, which no rule from training data reaches), the deployed "
        "policy's, the shortfall (their difference, and its share of the former), the "
        "evaluations that deployed the worse actor, and the target actor's own AUC and last "
        "return (whether it learned to act alone).",
        "",
        "| task | algorithm | seeds | better actor | deployed | shortfall | share "
        "| worse deployed | target actor | target actor, last |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for task, algorithm, table in rows:
        mean = table.mean()
        lines.append(
            f"| {task} | {algorithm} | {len(table)} | {mean.better_auc:.0f} | "
            f"{mean.deployed_auc:.0f} | {mean.shortfall:.0f} | {mean.shortfall_share:.1%} | "
            f"{int(table.worse_deployed.sum())} of {int(table.evaluations.sum())} | "
            f"{mean.target_auc:.0f} | {mean.target_last:.0f} |"
        )
    return [*lines, ""]


def load_similarity(folder: Path) -> pd.DataFrame | None:
    files = sorted((folder / "similarity").glob("*.csv"))
    if not files:
        return None
    table = pd.concat([pd.read_csv(f) for f in files], ignore_index=True)
    return table[table["variant"] == "text"]


def _shown(folder: Path) -> str:
    """`folder` relative to the working directory where it lies below it."""
    try:
        return folder.resolve().relative_to(Path.cwd().resolve()).as_posix()
    except ValueError:
        return folder.as_posix()


def run_section(results: ExperimentResults, folder: Path) -> list[str]:
    """What ran (and what of the planned grid did not), with the commands, machine and time."""
    name = folder.name
    lines = ["## What was run", ""]
    planned = folder / "experiment.yaml"
    spec = yaml.safe_load(planned.read_text()) if planned.exists() else None
    if spec:
        lines += [spec.get("description", ""), ""]
    if spec:
        lines += [
            "```",
            f"python trainers/sweep.py experiment={name}    # resumable: rerun to continue",
            f"python trainers/report.py {_shown(folder)}",
            "```",
            "",
        ]
    else:
        lines += ["The commands that made these runs are in this folder's README.md.", ""]
    jobs = folder / "jobs.csv"
    if jobs.exists():
        table = pd.read_csv(jobs)
        ran = table[table.state != "collected"]
        hosts = ", ".join(
            f"{h} ({c} CPUs)"
            for h, c in ran[["host", "cpus"]].drop_duplicates().itertuples(index=False)
        )
        lines += [
            f"Machine: {hosts or 'n/a'}, CPU only. {len(ran)} jobs ran, "
            f"{ran.wall_s.sum() / 3600:.1f} h of job wall time in all (the sum over jobs, "
            f"which may have run side by side); first job finished {table.finished.min()}, "
            f"last {table.finished.max()}.",
            "",
        ]
    lines += ["| task | algorithm | seeds done | frames |", "|---|---|---|---|"]
    for task in results.tasks:
        for algorithm in _ordered(results.algorithms(task)):
            seeds = results.seeds(task, algorithm)
            frames = results.runs[
                (results.runs.task == task) & (results.runs.algorithm == algorithm)
            ].frames.max()
            lines.append(f"| {task} | {algorithm} | {len(seeds)} ({seeds}) | {frames} |")
    if spec:
        done = {(t, a) for t in results.tasks for a in results.algorithms(t)}
        missing = [
            f"{t} {a}"
            for block in spec["grid"]
            for t in block["tasks"]
            for a in block["algorithms"]
            if (t, a) not in done
        ]
        lines += ["", "Not run yet: " + (", ".join(missing) if missing else "nothing") + "."]
    unfinished = results.runs[results.runs.status != "completed"]
    if not unfinished.empty:
        lines += [
            "",
            "Not completed (their rows so far are included): "
            + ", ".join(
                f"{r.task} {r.algorithm} seed {r.seed} ({r.status})"
                for r in unfinished.itertuples()
            )
            + ".",
        ]
    return [*lines, ""]


def default_family(tasks: Sequence[str]) -> list[str]:
    """The targets of one kind that the similarity claims compare: the damping targets where
    any ran (the paper's HalfCheetah family), else the kind with the most targets (Ant's
    legs, Humanoid's body; the first such kind on a tie)."""
    damping = [t for t in tasks if "/damping/" in f"/{t}"]
    if damping:
        return damping
    kinds: dict[str, list[str]] = {}
    for task in tasks:
        kinds.setdefault(task.rsplit("/", 1)[0], []).append(task)
    return max(kinds.values(), key=len, default=[])


def write_report(folder: str | Path, family: Sequence[str] | None = None) -> Path:
    """`<folder>/report.md` and its figures. `family`: the targets of one kind for the
    similarity claims (default: `default_family` of the results' targets)."""
    folder = Path(folder)
    results = ExperimentResults.load(folder)
    similarity = load_similarity(folder)
    family = list(family or default_family(results.tasks))
    planned = planned_tasks(folder)
    lines = [
        f"# {folder.name}: reduced-scale reproduction",
        "",
        "Generated by `trainers/report.py` from the runs in this folder. Every return is a "
        "deterministic evaluation (mean over the evaluation episodes); the AUC is the mean "
        "return over the run's evaluations (trapezoid over frames).",
        f"Statistics: {ci_method()}; the CI needs at least {MIN_SEEDS_FOR_CI} seeds "
        "(cells with fewer show none). tau CIs: two-sample percentile bootstrap of the "
        f"difference of the seed means ({REPS} resamples).",
        "",
        *seeds_note(folder),
        *run_section(results, folder),
        "## The paper's claims at this budget",
        "",
        f"APT-RL below is the `apt` cells ({describe_apt(folder)}); the "
        "authors' public code is `apt_authors`. Each verdict "
        "follows the rules of `aptrl_torchrl/analysis/claims.py`: a difference is better or "
        "worse when its 95% CI excludes 0, and *not worse* (at least as good) when its CI "
        f"reaches 0 with its lower end above -{MARGIN:.0%} of the baseline's mean |AUC|.",
        "",
        *[claim.line() for claim in judge_claims(results, family, similarity, planned)],
        "",
    ]
    if "apt_authors" in results.algorithms():
        lines += [
            "### The same claims for the authors' code (`apt_authors`, `preset=authors`)",
            "",
            *[
                claim.line()
                for claim in judge_claims(results, family, similarity, planned, "apt_authors")
            ],
            "",
        ]
    # the targets of the main comparison (all of them in an experiment without `apt` cells)
    main = [t for t in results.tasks if "apt" in results.algorithms(t)] or list(results.tasks)
    apt_variants = [*APT_VARIANTS, *(a for a in results.algorithms() if a.startswith("apt_"))]
    apt_variants = list(dict.fromkeys(apt_variants))
    band = "band: 95% stratified bootstrap CI of the mean over seeds"
    several = list(  # multi-source cells, drawn beside the main ones
        dict.fromkeys(a for t in results.tasks for a in multi_source_algorithms(results, t))
    )
    figures = [
        (
            "learning_curves.png",
            curves_figure(
                results,
                main,
                [*MAIN, *several],
                folder / "learning_curves.png",
                title=f"deterministic eval return, mean over seeds ({band})",
            ),
        ),
        ("tau.png", tau_figure(results, main, [a for a in MAIN if a != "sac"], folder / "tau.png")),
        (
            "beta.png",
            curves_figure(
                results,
                main,
                apt_variants,
                folder / "beta.png",
                column="beta",
                ylabel="beta_t (mean since the last eval)",
                title=f"APT-RL's beta_t ({band})",
            ),
        ),
        *(
            (
                f"{column}.png",
                curves_figure(
                    results,
                    main,
                    apt_variants,
                    folder / f"{column}.png",
                    column=column,
                    ylabel=ylabel,
                    title=f"{title} ({band})",
                ),
            )
            for column, ylabel, title in (
                ("q_gap", "Q(s, a_mu) - Q(s, a_pi)", "A_S - A_T's critic part"),
                (
                    "entropy_gap",
                    "alpha [log mu(a_mu|s) - log pi(a_pi|s)]",
                    "A_S - A_T's entropy part (soft form: gap = critic part - this)",
                ),
            )
        ),
        (
            "source_return.png",
            curves_figure(
                results,
                main,
                apt_variants,
                folder / "source_return.png",
                column="source_eval_return",
                ylabel="source actor's return",
                title=f"the source actor's return on the target while APT-RL trains it ({band})",
            ),
        ),
        (
            "eval_length.png",
            curves_figure(
                results,
                main,
                [*MAIN, *apt_variants, *several],
                folder / "eval_length.png",
                column="eval_length",
                ylabel="episode length (steps)",
                title="the deployed policy's evaluation episode length: a robot that falls "
                f"ends its episode early ({band})",
            ),
        ),
        (
            "action_gap.png",
            curves_figure(
                results,
                main,
                apt_variants,
                folder / "action_gap.png",
                column="action_gap_target_states",
                ylabel="mean |a_mu - a_pi| per action dim",
                title=f"where APT-RL's two actors part, on the target actor's own states ({band})",
            ),
        ),
    ]
    figures.append(
        ("source_weights.png", source_weights_figure(results, folder / "source_weights.png"))
    )
    extras = [t for t in results.tasks if set(results.algorithms(t)) - set(MAIN)]
    if extras:
        figures.append(
            (
                "ablations.png",
                curves_figure(
                    results,
                    extras,
                    _ordered(results.algorithms(extras[0])),
                    folder / "ablations.png",
                    title=f"fixed beta (Fig. 6) and REPAINT on {', '.join(extras)} ({band})",
                ),
            )
        )
    lines += ["## Figures", ""]
    lines += [f"![{name}]({name})" for name, path in figures if path is not None]
    lines += ["", "## Final return and AUC per target", ""]
    for task in results.tasks:
        lines += [f"### {task}", "", *task_table(results, task), ""]
    lines += transfer_section(results)
    lines += deployment_section(results)
    lines += multi_source_section(results)
    lines += authors_log_section(results)
    lines += aggregate_section(results, folder)
    if similarity is not None:
        for family_name, table in similarity.groupby("family"):
            path = folder / f"similarity_{family_name}.png"
            similarity_figure(table, path, f"{family_name}: Xi to the source (lower: more similar)")
            lines += [
                "## Task similarity (Algorithm `alg:task_sim`)",
                "",
                f"![{path.name}]({path.name})",
                "",
            ]
    out = folder / "report.md"
    out.write_text("\n".join(lines).rstrip() + "\n")
    return out
