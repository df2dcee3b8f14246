"""The documentation's generated pages, none written by hand:

* `docs/reference/options.md`: every script option with its default and its comment, read
  from the config files of `trainers/config/`;
* `docs/results/`: a page per experiment of `results/` (its description, seed role, the
  commit and wall time of every cell from `jobs.csv`, then its generated `report.md` with the
  figures), an index with the claims over the three robots (`results/claims.md`);
* the README's results table, between its `results-table` markers (`results/claims.md`).

    python trainers/docs_pages.py            # write the pages (and copy the figures)
    python trainers/docs_pages.py --check    # exit 1 if a committed page differs

The figures are copied into `docs/results/<experiment>/` (git-ignored) when the pages are
written; `make docs` does it. `tests/test_docs_pages.py` runs the check, so no page and no
number in them can drift from the configs and the results.
"""

from __future__ import annotations

import argparse
import csv
import re
import shutil
import sys
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
CONFIG = ROOT / "trainers" / "config"
OPTIONS_PAGE = ROOT / "docs" / "reference" / "options.md"
RESULTS = ROOT / "results"
RESULTS_PAGES = ROOT / "docs" / "results"
README = ROOT / "README.md"
MARKERS = ("<!-- results-table:start -->", "<!-- results-table:end -->")
# the scripts' configs, in the order a user meets them; each script file names its own
SCRIPTS = (
    ("off_policy", "shared by sac.py, apt.py, finetune.py and zeroshot.py"),
    ("apt", "trainers/apt.py: APT-RL (after off_policy)"),
    ("sac", "trainers/sac.py: SAC from scratch (after off_policy)"),
    ("finetune", "trainers/finetune.py: the source fine-tuned with SAC (after off_policy)"),
    ("zeroshot", "trainers/zeroshot.py: the unchanged source (after off_policy)"),
    ("repaint", "trainers/repaint.py: REPAINT (PPO with the source)"),
    ("sweep", "trainers/sweep.py: an experiment's grid"),
    ("report", "trainers/report.py: an experiment's report"),
    ("evaluate", "trainers/evaluate.py: a checkpoint's episodes"),
    ("similarity", "trainers/similarity.py: task similarity (Algorithm alg:task_sim)"),
    ("tau", "trainers/tau.py: tau against a finished scratch run"),
    ("fourroom", "trainers/fourroom.py: the four-room problem and Theorem 2"),
    ("claims_table", "trainers/claims_table.py: the claims over the three robots"),
    ("plot_beta", "trainers/plot_beta.py: beta curves"),
    ("replay_deployment", "trainers/replay_deployment.py: deployment rules replayed"),
    ("task_gaps", "trainers/task_gaps.py: how far each target moves the robot"),
)
KEY = re.compile(r"^(?P<indent> *)(?P<key>[A-Za-z_][\w.]*):(?P<rest>.*)$")
SKIPPED = ("defaults", "hydra")  # Hydra's own keys


@dataclass
class Option:
    key: str  # dotted
    default: str
    comment: list[str] = field(default_factory=list)


def split_comment(text: str) -> tuple[str, str]:
    """A YAML value and its trailing comment (a '#' after a space, outside quotes)."""
    quote = None
    for i, char in enumerate(text):
        if char in "'\"":
            quote = None if quote == char else quote or char
        elif char == "#" and quote is None and (i == 0 or text[i - 1] == " "):
            return text[:i].strip(), text[i + 1 :].strip()
    return text.strip(), ""


def read_options(path: Path) -> tuple[list[str], list[Option]]:
    """A config file's opening comment (its description) and its options, nested keys dotted;
    a comment line below an option, indented past its key, continues the option's comment."""
    lines = path.read_text().splitlines()
    header: list[str] = []
    for line in lines:
        if not line.startswith("#"):
            break
        text = line.lstrip("#").strip()
        if not text.startswith("@package"):
            header.append(text)
    options: list[Option] = []
    parents: list[tuple[int, str]] = []
    last: Option | None = None
    last_indent = 0
    skipping: int | None = None
    for line in lines:
        stripped = line.strip()
        if stripped.startswith("#"):
            if last is not None and len(line) - len(line.lstrip()) > last_indent:
                last.comment.append(stripped.lstrip("#").strip())
            continue
        match = KEY.match(line)
        if not match:
            last = None if stripped else last
            continue
        indent, key = len(match["indent"]), match["key"]
        if skipping is not None and indent > skipping:
            continue
        skipping = None
        if indent == 0 and key in SKIPPED:
            skipping, last = 0, None
            continue
        parents = [(i, k) for i, k in parents if i < indent]
        value, comment = split_comment(match["rest"])
        dotted = ".".join([k for _, k in parents] + [key])
        if value:  # a leaf
            last = Option(dotted, value, [comment] if comment else [])
            last_indent = indent
            options.append(last)
        else:  # a section: its comment describes what follows
            parents.append((indent, key))
            last = None
            if comment:
                options.append(Option(dotted, "", [comment]))
    return header, options


def cell(text: str) -> str:
    """`text` safe in a Markdown table cell (pipes escaped, <...> shown, not read as HTML)."""
    return text.replace("|", "\\|").replace("<", "&lt;").replace(">", "&gt;")


def options_page() -> str:
    """The options reference, one table per script config and one per preset."""
    out = [
        "# Script options",
        "",
        "Generated by `python trainers/docs_pages.py` from the config files of",
        "`trainers/config/` and their comments; do not edit by hand. Every option is a Hydra",
        "override (`python trainers/apt.py loss.j2_scale=critic`). A script's config lists",
        "`off_policy` first, then its own file, then the `preset` group.",
        "",
    ]
    for name, role in SCRIPTS:
        out += section(CONFIG / f"{name}.yaml", f"`{name}.yaml`: {role}")
    for path in sorted((CONFIG / "preset").glob("*.yaml")):
        out += section(path, f"`preset={path.stem}`")
    return "\n".join(out).rstrip() + "\n"


def section(path: Path, title: str) -> list[str]:
    header, options = read_options(path)
    lines = [f"## {title}", ""]
    if header:
        lines += [" ".join(header), ""]
    if options:
        lines += ["| option | default | what it does |", "|---|---|---|"]
        for option in options:
            default = option.default.replace("|", "\\|")
            default = f"`{default}`" if default else "(section)"
            lines.append(f"| `{option.key}` | {default} | {cell(' '.join(option.comment))} |")
        lines.append("")
    return lines


# -- results pages --------------------------------------------------------------------------
def experiments() -> list[Path]:
    """The results folders with a generated report, by name."""
    return sorted(p.parent for p in RESULTS.glob("*/report.md"))


def seed_roles() -> dict[str, str]:
    """experiment -> its seeds and role, from `trainers/config/seed_registry.yaml`."""
    registry = yaml.safe_load((CONFIG / "seed_registry.yaml").read_text())
    roles = {}
    for entry in registry["sets"]:
        seeds = ", ".join(map(str, entry["seeds"]))
        for name in entry.get("experiments") or ():
            roles[name] = f"{entry['role']} (seeds {seeds})"
        for name in entry.get("verdicts_before") or ():
            roles[name] = f"verdict, made before the set chose (seeds {seeds}; {entry['note']})"
    return roles


def description(folder: Path) -> str:
    path = folder / "experiment.yaml"
    data = yaml.safe_load(path.read_text()) if path.is_file() else {}
    return " ".join(str((data or {}).get("description") or "").split())


def cells_table(folder: Path) -> list[str]:
    """Each cell's seeds, the commit(s) its jobs ran at and their wall time (`jobs.csv`)."""
    path = folder / "jobs.csv"
    if not path.is_file():
        return []
    cells: dict[tuple[str, str], dict] = defaultdict(lambda: {"seeds": [], "commits": [], "s": 0.0})
    with path.open() as f:
        for row in csv.DictReader(f):
            cell = cells[row["task"], row["algorithm"]]
            cell["seeds"] += row["seeds"].split()
            commit = (row.get("commit") or "")[:7]
            if commit and commit not in cell["commits"]:
                cell["commits"].append(commit)
            cell["s"] += float(row.get("wall_s") or 0)
    lines = [
        "| task | algorithm | seeds | commit | wall time (min) |",
        "|---|---|---|---|---|",
    ]
    for (task, algorithm), cell in sorted(cells.items()):
        lines.append(
            f"| {task} | {algorithm} | {' '.join(cell['seeds'])} | "
            f"{', '.join(cell['commits']) or '-'} | {cell['s'] / 60:.0f} |"
        )
    return [*lines, ""]


def experiment_page(folder: Path, roles: dict[str, str]) -> str:
    name = folder.name
    report = (folder / "report.md").read_text().splitlines()
    body = report[1:] if report and report[0].startswith("# ") else report
    body = [re.sub(r"\]\(([^)/]+\.png)\)", rf"]({name}/\1)", line) for line in body]
    lines = [f"# {name}", ""]
    if description(folder):
        lines += [description(folder), ""]
    lines += [f"Seed role: {roles.get(name, 'not in the seed registry')}.", ""]
    cells = cells_table(folder)
    if cells:
        lines += ["## Cells: where and when they ran", "", *cells]
    lines += [
        "## Report",
        "",
        f"Generated by `python trainers/report.py results/{name}` (`results/{name}/report.md`).",
        *[("#" + line if line.startswith("## ") else line) for line in body],
    ]
    return "\n".join(lines).rstrip() + "\n"


def claims_table() -> list[str]:
    """The table of `results/claims.md` (generated by `trainers/claims_table.py`)."""
    lines = (RESULTS / "claims.md").read_text().splitlines()
    return [line for line in lines if line.startswith("|")]


def results_index(roles: dict[str, str]) -> str:
    lines = [
        "# Results",
        "",
        "Every page below is generated from the committed `results/` folders by",
        "`python trainers/docs_pages.py`. The paper's claims over the three robots",
        "(`results/claims.md`, `python trainers/claims_table.py`):",
        "",
        *claims_table(),
        "",
        "| experiment | seed role | what it measures |",
        "|---|---|---|",
    ]
    for folder in experiments():
        lines.append(
            f"| [{folder.name}]({folder.name}.md) | {roles.get(folder.name, '-')} | "
            f"{description(folder)} |"
        )
    return "\n".join(lines) + "\n"


def readme_text() -> str:
    """The README with its results table (between `MARKERS`) regenerated."""
    text = README.read_text()
    start, end = MARKERS
    if start not in text or end not in text:
        raise SystemExit(f"README.md lacks the markers {start} ... {end}.")
    head, rest = text.split(start, 1)
    _, tail = rest.split(end, 1)
    table = "\n".join(claims_table())
    return f"{head}{start}\n{table}\n{end}{tail}"


def pages() -> dict[Path, str]:
    roles = seed_roles()
    out = {OPTIONS_PAGE: options_page(), RESULTS_PAGES / "index.md": results_index(roles)}
    for folder in experiments():
        out[RESULTS_PAGES / f"{folder.name}.md"] = experiment_page(folder, roles)
    out[README] = readme_text()
    return out


def copy_figures() -> None:
    """Each experiment's figures beside its page (git-ignored; mkdocs serves them)."""
    for folder in experiments():
        target = RESULTS_PAGES / folder.name
        target.mkdir(parents=True, exist_ok=True)
        for png in folder.glob("*.png"):
            shutil.copy2(png, target / png.name)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="fail if a committed page differs")
    args = parser.parse_args(argv)
    stale = []
    expected = pages()
    if args.check:
        stale = [p for p, text in expected.items() if not p.is_file() or p.read_text() != text]
        known = set(expected)
        stale += [p for p in RESULTS_PAGES.glob("*.md") if p not in known]  # a removed folder
    else:
        for path in RESULTS_PAGES.glob("*.md"):
            if path not in expected:
                path.unlink()
        for path, text in expected.items():
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)
        copy_figures()
        print(f"wrote {len(expected)} pages and the figures")
    if stale:
        shown = ", ".join(str(p.relative_to(ROOT)) for p in stale)
        print(f"stale: {shown}; run python trainers/docs_pages.py")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
