"""The report's statistics, claims and script on hand-made results with known answers."""

from __future__ import annotations

import csv
import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from aptrl_torchrl.analysis.claims import (
    INCONCLUSIVE,
    NOT_REPRODUCED,
    REPRODUCED,
    claim_beats_scratch,
    claim_beta,
    claim_fixed_beta,
    claim_tau_follows_similarity,
    difference,
    judge_claims,
    tau_gap,
)
from aptrl_torchrl.analysis.experiment_results import ExperimentResults
from aptrl_torchrl.analysis.statistics import (
    aggregate_estimates,
    curve_bands,
    difference_band,
    improvement_probability,
    performance_profiles,
)

ROOT = Path(__file__).resolve().parents[1]
FRAMES = [0, 1000, 2000, 3000]
DAMPING = [f"halfcheetah/damping/T{k}" for k in (1, 2, 4)]


def write_run(
    folder: Path, returns, beta=None, source=None, task="halfcheetah/damping/T1", extra=None
):
    """A run's files; `extra`: more metrics columns, {name: a value per eval}."""
    folder.mkdir(parents=True)
    extra = extra or {}
    fields = ["frames", "updates", "eval_return"]
    fields += (["beta"] if beta is not None else []) + (["source_eval_return"] if source else [])
    with (folder / "metrics.csv").open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(fields + list(extra))
        for i, value in enumerate(returns):
            row = [FRAMES[i], max(0, FRAMES[i] - 1000), value]
            row += ([beta[i]] if beta is not None else []) + ([source[i]] if source else [])
            writer.writerow(row + [values[i] for values in extra.values()])
    (folder / "summary.json").write_text(json.dumps({"status": "completed", "wall_time_s": 1.0}))
    (folder / "config.yaml").write_text(f"task: {task}\ncollector:\n  total_frames: 3000\n")


def make_results(root: Path, tau: dict[str, float], beta=(2.0, 0.5, 1.0, 1.0)) -> Path:
    """Five seeds of sac (returns 0, r, 2r, 3r with r = 100 + seed) and of apt (sac's plus
    tau[task] at every eval after the first) on each task."""
    for task, gain in tau.items():
        for seed in range(5):
            r = 100 + seed
            sac = [0, r, 2 * r, 3 * r]
            write_run(root / task / "sac" / f"seed{seed}", sac, task=task)
            apt = [sac[0]] + [v + gain for v in sac[1:]]
            write_run(
                root / task / "apt" / f"seed{seed}",
                apt,
                beta=list(beta),
                source=[50, 60, 70, 80],
                task=task,
            )
    return root


def test_statistics_have_their_known_values():
    scores = np.arange(1.0, 9.0).reshape(8, 1)  # IQM: mean of the middle half, 3..6
    assert aggregate_estimates({"x": scores})["x"].point == pytest.approx(4.5)
    low, high = np.zeros((5, 2)), np.ones((5, 2))
    assert improvement_probability(high, low).point == 1.0
    assert improvement_probability(low, low).point == 0.5  # ties count half
    mean, lo, hi = difference_band(np.full((5, 3), 7.0), np.full((5, 3), 2.0))
    assert np.allclose(mean, 5) and np.allclose(lo, 5) and np.allclose(hi, 5)
    curves = np.random.default_rng(0).normal(size=(6, 1, 4))
    m, lo, hi = curve_bands({"x": curves})["x"]
    assert np.allclose(m, curves.mean(axis=(0, 1))) and np.all(lo <= m) and np.all(m <= hi)


def test_an_interval_depends_on_its_own_scores_only():
    """rliable draws from numpy's global generator: an interval must not change with what was
    drawn before it, nor with the other algorithms beside it, and the caller's generator is
    left as it was."""
    x = np.random.default_rng(1).normal(size=(5, 1))
    y = np.random.default_rng(2).normal(size=(5, 1))
    np.random.seed(3)
    alone = aggregate_estimates({"x": x})["x"]
    before = np.random.get_state()[1].copy()
    np.random.random(7)  # a different global state
    beside = aggregate_estimates({"y": y, "x": x})["x"]
    assert beside == alone
    np.random.seed(3)
    improvement_probability(x, y)
    assert np.array_equal(np.random.get_state()[1], before)
    profile = performance_profiles({"x": x}, [0.0])[1]["x"]
    np.random.random(5)
    assert np.array_equal(performance_profiles({"y": y, "x": x}, [0.0])[1]["x"], profile)


def test_differences_and_claims_follow_the_known_gains(tmp_path):
    results = ExperimentResults.load(
        make_results(tmp_path, dict(zip(DAMPING, [900, 500, 100], strict=True)))
    )
    # AUC over 3000 frames of (0, g, g, g) is g * 2.5 / 3
    assert difference(results, DAMPING[0], "apt", "sac").point == pytest.approx(900 * 2.5 / 3)
    assert difference(results, DAMPING[1], "apt", "sac", "final").point == pytest.approx(500)
    assert claim_beats_scratch(results, results.tasks).verdict == REPRODUCED
    unfinished = claim_beats_scratch(results, results.tasks, [*DAMPING, "halfcheetah/reward/T1"])
    assert unfinished.verdict == INCONCLUSIVE and "Not run yet: halfcheetah/reward/T1" in (
        unfinished.evidence
    )
    claim = claim_tau_follows_similarity(results, DAMPING, None)
    assert claim.verdict == REPRODUCED, claim.evidence
    gap = tau_gap(results, DAMPING[0], DAMPING[1])
    assert gap.point == pytest.approx(400 * 2.5 / 3) and gap.low < gap.point < gap.high
    beta = claim_beta(results, DAMPING)  # 2.0, then 0.5; the last three average 0.83
    assert beta.verdict == REPRODUCED, beta.evidence
    assert claim_fixed_beta(results, DAMPING).verdict == INCONCLUSIVE  # none ran


def test_reversed_gains_refute_the_claims(tmp_path):
    results = ExperimentResults.load(
        make_results(tmp_path, dict(zip(DAMPING, [-100, 500, 900], strict=True)))
    )
    assert claim_beats_scratch(results, results.tasks).verdict == NOT_REPRODUCED
    assert claim_tau_follows_similarity(results, DAMPING, None).verdict == NOT_REPRODUCED


def test_the_authors_cells_get_their_own_verdicts(tmp_path):
    """`apt_authors` judged on its own runs: a copy of the reversed gains' APT-RL cells."""
    from aptrl_torchrl.analysis.report import write_report

    good = make_results(tmp_path / "good", dict(zip(DAMPING, [900, 500, 100], strict=True)))
    bad = make_results(tmp_path / "bad", dict(zip(DAMPING, [-100, 500, 900], strict=True)))
    for task in DAMPING:
        (bad / task / "apt").rename(good / task / "apt_authors")
    results = ExperimentResults.load(good)
    default, authors = (judge_claims(results, DAMPING, apt=a) for a in ("apt", "apt_authors"))
    assert [c.verdict for c in default[:1] + default[3:5]] == [REPRODUCED] * 3
    assert [authors[0].verdict, authors[3].verdict] == [NOT_REPRODUCED, NOT_REPRODUCED]
    assert authors[5].verdict == INCONCLUSIVE and "apt_authors" in authors[5].evidence
    section = write_report(good).read_text().split("### The same claims for the authors' code")
    assert len(section) == 2 and "1. **APT-RL >= SAC" in section[1]


def test_a_small_loss_within_the_margin_is_at_least_as_good(tmp_path):
    """Claim 1's equivalence margin: a difference whose CI reaches 0 and stays above -10% of
    SAC's mean |AUC| is "not worse"; one whose CI lies below 0 is worse."""
    near = ExperimentResults.load(make_results(tmp_path / "near", {DAMPING[0]: -1}))
    claim = claim_beats_scratch(near, near.tasks)
    assert claim.verdict == REPRODUCED and "(not worse)" in claim.evidence
    far = ExperimentResults.load(make_results(tmp_path / "far", {DAMPING[0]: -60}))
    assert claim_beats_scratch(far, far.tasks).verdict == NOT_REPRODUCED


def test_a_beta_that_does_not_drop_early_refutes_the_beta_claim(tmp_path):
    tasks = dict(zip(DAMPING, [100, 100, 100], strict=True))
    results = ExperimentResults.load(make_results(tmp_path, tasks, beta=(0.9, 1.0, 1.0, 1.0)))
    claim = claim_beta(results, DAMPING)
    assert claim.verdict == NOT_REPRODUCED and "early drop 0.00" in claim.evidence


def test_fixed_beta_is_judged_on_the_least_similar_target(tmp_path):
    """Claim 6 ablates beta on the family's least similar target (T4 by its level)."""
    folder = make_results(tmp_path, dict(zip(DAMPING, [300, 300, 300], strict=True)))
    for seed in range(5):  # fixed beta 2 on T2 only: no verdict
        r = 100 + seed
        write_run(folder / DAMPING[1] / "apt_beta2" / f"seed{seed}", [0, r, 2 * r, 3 * r])
    claim = claim_fixed_beta(ExperimentResults.load(folder), DAMPING)
    assert claim.verdict == INCONCLUSIVE and DAMPING[2] in claim.evidence
    for seed in range(5):  # on T4, below the default: reproduced
        r = 100 + seed
        write_run(folder / DAMPING[2] / "apt_beta2" / f"seed{seed}", [0, r, 2 * r, 3 * r])
    assert claim_fixed_beta(ExperimentResults.load(folder), DAMPING).verdict == REPRODUCED


def test_beta_that_never_nears_one_refutes_the_beta_claim(tmp_path):
    tasks = dict(zip(DAMPING, [100, 100, 100], strict=True))
    results = ExperimentResults.load(make_results(tmp_path, tasks, beta=(0.9, 0.5, 0.5, 0.5)))
    assert claim_beta(results, results.tasks).verdict == NOT_REPRODUCED


def test_report_script_writes_tables_claims_and_figures(tmp_path):
    folder = make_results(tmp_path / "toy", dict(zip(DAMPING, [900, 500, 100], strict=True)))
    done = subprocess.run(
        [sys.executable, "trainers/report.py", str(folder)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    report = (folder / "report.md").read_text()
    claims = [line for line in report.splitlines() if line[:3] in {f"{k}. " for k in range(1, 7)}]
    assert len(claims) == 6 and claims[0].split("**: ")[1].startswith("reproduced.")
    t1 = report.split("### halfcheetah/damping/T1")[1]
    apt = next(line for line in t1.splitlines() if line.startswith("| apt |"))
    cells = [c.strip() for c in apt.strip("|").split("|")]
    assert cells[1] == "5" and cells[3] == "1206 ± 5"  # final: 3 * (100..104) + 900
    point, low, high = (
        float(x) for x in cells[7].replace("[", "").replace("]", "").replace(",", "").split()
    )
    assert point == 900 and low < 900 < high  # tau_return: the gain, seeds resampled apart
    for name in ("learning_curves", "tau", "beta", "source_return", "performance_profile"):
        assert (folder / f"{name}.png").stat().st_size > 0
    assert "IQM" in report and "stratified" in report
    section = report.split("## APT-RL against fine-tuning, the unchanged source and SAC")[1]
    t1_row = next(line for line in section.splitlines() if line.startswith(f"| {DAMPING[0]} | "))
    assert t1_row.endswith("(better) |") and t1_row.count("–") == 2  # no fine-tuning ran


def test_a_report_without_default_cells_still_has_its_figures(tmp_path):
    """An experiment of APT-RL variants only (no `apt` cell): curves of every target."""
    from aptrl_torchrl.analysis.report import write_report

    folder = make_results(tmp_path / "toy", {DAMPING[0]: 300})
    (folder / DAMPING[0] / "apt").rename(folder / DAMPING[0] / "apt_variant")
    report = write_report(folder).read_text()
    assert "| apt_variant |" in report
    for name in ("learning_curves.png", "beta.png", "source_return.png"):
        assert (folder / name).stat().st_size > 1000


def test_the_parts_of_the_advantage_gap_are_drawn_when_logged(tmp_path):
    """entropy_gap = alpha * log_prob_gap per eval; their figures only where runs log them."""
    from aptrl_torchrl.analysis.report import write_report

    folder = make_results(tmp_path / "toy", {DAMPING[0]: 300})
    assert not (write_report(folder).parent / "q_gap.png").exists()
    parts = {"q_gap": [1.0, -2.0, 0.5, 0.0], "alpha": [0.2, 0.1, 0.1, 0.05]}
    parts["log_prob_gap"] = [4.0, 6.0, -2.0, 10.0]
    write_run(folder / DAMPING[0] / "apt_logged" / "seed0", [0, 1, 2, 3], extra=parts)
    results = ExperimentResults.load(folder)
    frames, entropy_gap = results.curve_matrix(DAMPING[0], "apt_logged", "entropy_gap")
    np.testing.assert_allclose(entropy_gap[0], [0.8, 0.6, -0.2, 0.5])
    write_report(folder)
    for name in ("q_gap.png", "entropy_gap.png"):
        assert (folder / name).stat().st_size > 1000


def test_episode_lengths_and_action_gaps_are_drawn_when_logged(tmp_path):
    """eval_length (a Humanoid that falls ends early) and the actors' action gap: a figure
    each, only once runs log them."""
    from aptrl_torchrl.analysis.report import write_report

    folder = make_results(tmp_path / "toy", {DAMPING[0]: 300})
    write_report(folder)
    assert not (folder / "eval_length.png").exists() and not (folder / "action_gap.png").exists()
    logged = {
        "eval_length": [1000, 200, 350, 1000],
        "action_gap_target_states": [0.9, 0.5, 0.3, 0.2],
    }
    for seed in range(5):
        write_run(folder / DAMPING[0] / "apt_logged" / f"seed{seed}", [0, 1, 2, 3], extra=logged)
    results = ExperimentResults.load(folder)
    _, lengths = results.curve_matrix(DAMPING[0], "apt_logged", "eval_length")
    np.testing.assert_allclose(lengths, [logged["eval_length"]] * 5)
    write_report(folder)
    for name in ("eval_length.png", "action_gap.png"):
        assert (folder / name).stat().st_size > 1000


def test_every_algorithm_of_a_large_report_gets_its_own_line():
    """Up to 20 variants beyond the named ones: no two share colour and line style."""
    from aptrl_torchrl.analysis.report_figures import COLORS, color, line_style

    names = [*COLORS, *(f"apt_variant{i}" for i in range(12))]
    looks = {(color(name, i), line_style(name)) for i, name in enumerate(names)}
    assert len(looks) == len(names)


def test_the_similarity_claims_compare_one_kind_of_target():
    """HalfCheetah's damping targets where any ran, beside a reward target; else the kind
    with the most targets, so Ant's legs get the fine-tuning and beta claims too."""
    from aptrl_torchrl.analysis.report import default_family

    cheetah = ["halfcheetah/reward/T1", "halfcheetah/damping/T1", "halfcheetah/damping/T4"]
    assert default_family(cheetah) == ["halfcheetah/damping/T1", "halfcheetah/damping/T4"]
    assert default_family(["ant/legs/T1", "ant/legs/T3"]) == ["ant/legs/T1", "ant/legs/T3"]
    mixed = ["halfcheetah/reward/T1", "ant/legs/T1", "ant/legs/T3"]
    assert default_family(mixed) == ["ant/legs/T1", "ant/legs/T3"]
    assert default_family([]) == []


def test_the_report_says_how_the_apt_cells_ran(tmp_path):
    """`describe_apt` reads one `apt` run's config: the scripts' null source frames are half
    of the warm-up, the actor choice is named (a config from before the choice component by
    its behaviour and deployment), and so are the floor and the probes where they run
    (several candidates)."""
    from aptrl_torchrl.analysis.report import describe_apt

    run = tmp_path / "halfcheetah" / "damping" / "T1" / "apt" / "seed0"
    run.mkdir(parents=True)
    config = run / "config.yaml"
    config.write_text(
        "loss: {advantage: worth, return_guard: true, source_critic: own}\n"
        "collector: {source_frames: null, init_random_frames: 2000}\n"
        "choice: {rule: evidence}\n"
    )
    text = describe_apt(tmp_path)
    assert "advantage `worth`, return guard, source critic `own`" in text
    assert "1000 source-acted warm-up frames" in text
    assert text.endswith("choice `evidence`")
    config.write_text(config.read_text() + "source_floor: true\n")
    assert describe_apt(tmp_path).endswith("choice `evidence`, source floor")
    assert "temperature" not in describe_apt(tmp_path)
    config.write_text(config.read_text().replace("return_guard: true", "source_alpha: own"))
    assert "critic `own`, the source's own temperature, 1000 source-acted" in describe_apt(tmp_path)
    assert "probes" not in describe_apt(tmp_path)
    config.write_text(
        config.read_text().replace(
            "init_random_frames: 2000", "init_random_frames: 2000, source_probe_frames: 250"
        )
    )
    assert "probes" not in describe_apt(tmp_path)  # one source and no random probe: none run
    config.write_text(config.read_text() + "source: [a.pt, b.pt]\n")
    text = describe_apt(tmp_path)
    assert "1000 source-acted warm-up frames (250-frame probes per source, then the best)" in text
    config.write_text(
        config.read_text().replace(
            "source_probe_frames: 250", "source_probe_frames: 250, random_probe: true"
        )
    )
    assert "probes per source and random actions, then" in describe_apt(tmp_path)
    config.write_text(config.read_text().replace("source: [a.pt, b.pt]", "source: a.pt"))
    assert "probes per source and random actions, then" in describe_apt(tmp_path)
    config.write_text(  # a run of a commit before the choice component
        "loss: {advantage: soft}\ncollector: {source_frames: 0, init_random_frames: 2000, "
        "behaviour: worth}\ndeploy: returns\n"
    )
    assert describe_apt(tmp_path).endswith("behaviour `worth`, deployed `returns`")


def test_the_multi_source_section_compares_with_the_better_single_source(tmp_path):
    """`apt_multi` (sources a.pt, b.pt) against `apt_b` (b alone, the better single source),
    b fine-tuned and unchanged, and SAC; its early weights favour b (beta1 > beta0 up to 5k
    frames)."""
    from aptrl_torchrl.analysis.report import write_report

    task = "halfcheetah/reward/T1"
    for seed in range(5):
        r = 100 + seed
        sac = [0, r, 2 * r, 3 * r]
        cells = {
            "sac": (sac, {}, None),
            "apt_a": ([v - 50 for v in sac], {}, "a.pt"),
            "apt_b": ([v + 200 for v in sac], {}, "b.pt"),
            "apt_multi": (
                [-2000, *(v + 400 for v in sac[1:])],  # source 0 (a) deployed at frame 0
                {"beta0": [np.nan, 0.1, 0.2, 0.1], "beta1": [np.nan, 2.0, 3.0, 1.0]},
                "[a.pt, b.pt]",
            ),
            "finetune_a": ([v + 900 for v in sac], {}, "a.pt"),  # not the helpful source's
            "finetune_b": ([v + 600 for v in sac], {}, "b.pt"),
            "apt_multi_cup": (  # the same curve 100 lower after frame 0
                [-2000, *(v + 300 for v in sac[1:])],
                {"beta0": [np.nan, 0.1, 0.2, 0.1], "beta1": [np.nan, 2.0, 3.0, 1.0]},
                "[a.pt, b.pt]",
            ),
        }
        if seed == 0:  # deterministic: one seed
            cells["zeroshot_b"] = ([150] * 4, {}, "b.pt")
        for algorithm, (returns, extra, source) in cells.items():
            folder = tmp_path / task / algorithm / f"seed{seed}"
            write_run(folder, returns, beta=[1.0] * 4, task=task, extra=extra)
            if source is not None:
                config = folder / "config.yaml"
                config.write_text(config.read_text() + f"source: {source}\n")
    report = write_report(tmp_path).read_text()
    section = report.split("## Several sources")[1].split("\n## ")[0]
    assert "`apt_multi` on halfcheetah/reward/T1" in section
    assert "The helpful one (higher single-source AUC): `b.pt`" in section
    better = next(line for line in section.splitlines() if "better single source (`apt_b`)" in line)
    sac = next(line for line in section.splitlines() if "SAC (`sac`)" in line)
    assert "| worse |" in better and better.endswith("| better |")  # with, without frame 0
    assert "| better |" in sac and sac.endswith("| better |")
    tuned = next(line for line in section.splitlines() if "helpful source fine-tuned" in line)
    assert "(`finetune_b`)" in tuned and tuned.endswith("| worse |")  # 200 lower throughout
    unchanged = next(line for line in section.splitlines() if "helpful source unchanged" in line)
    assert "(`zeroshot_b`)" in unchanged
    assert "beta0 (a.pt) 0.133, beta1 (b.pt) 2: they favour the helpful source" in section
    cup = section.split("`apt_multi_cup` on halfcheetah/reward/T1")[1]
    assert "multi-source (`apt_multi`)" not in section.split("`apt_multi_cup` on")[0]
    versus = next(line for line in cup.splitlines() if "multi-source (`apt_multi`)" in line)
    assert versus.endswith("| worse |")  # 100 lower at every evaluation after frame 0
    assert (tmp_path / "source_weights.png").stat().st_size > 1000
    shutil.rmtree(tmp_path / task / "apt_b")  # until b's own cell has run, no verdict on it
    section = write_report(tmp_path).read_text().split("## Several sources")[1]
    assert "Single-source cells ran for `a.pt` only." in section
    assert "| a.pt alone (`apt_a`) |" in section and "not yet known to help" in section
    assert "| a.pt fine-tuned (`finetune_a`) |" in section
    assert "| b.pt fine-tuned (`finetune_b`) |" in section  # b's own cells, without apt_b
    assert "| b.pt unchanged (`zeroshot_b`) |" in section
    for cell in ("apt_a", "finetune_a", "finetune_b", "zeroshot_b", "sac"):
        shutil.rmtree(tmp_path / task / cell)
    section = write_report(tmp_path).read_text().split("## Several sources")[1]
    first = section.split("`apt_multi_cup` on")[0]
    assert "No cell to compare with has run on this target yet." in first
    assert "| `apt_multi` minus |" not in first


def test_the_claims_table_judges_each_robot_on_its_own_targets(tmp_path):
    """One column per robot: the report's verdict on that column's targets only, the deciding
    comparison and the experiment; a robot whose experiment has not run says so."""
    from aptrl_torchrl.analysis.robots_table import CLAIMS, claims_table

    make_results(tmp_path / "cheetah", {DAMPING[0]: 300, "halfcheetah/reward/T1": -400})
    columns = [
        ("damping", "cheetah", "halfcheetah/damping/"),
        ("reward", "cheetah", "halfcheetah/reward/"),
        ("humanoid", "humanoid_none", "humanoid/body/"),
    ]
    lines = claims_table(tmp_path, columns).splitlines()
    assert lines[0] == "| claim | damping | reward | humanoid |" and len(lines) == 2 + len(CLAIMS)
    beats_sac = [cell.strip() for cell in lines[2].strip("|").split("|")]
    assert beats_sac[1].startswith("**reproduced**: halfcheetah/damping/T1: 250 ")  # AUC: 5/6
    assert beats_sac[2].startswith("**not reproduced**: halfcheetah/reward/T1: -333 ")
    assert beats_sac[1].endswith("(cheetah)") and "reward" not in beats_sac[1]
    assert beats_sac[3] == "not run yet (humanoid_none)"
