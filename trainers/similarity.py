"""Task similarity of a family's targets to its source: `python trainers/similarity.py family=ant`.

Fits dynamics and reward models for the source and each target (progress bar), prints Xi^P and
Xi^R in every variant and saves the bar plot of the paper's Fig. `fig:task_sim`.
"""

from __future__ import annotations

from pathlib import Path

import hydra
import matplotlib
import torch
from omegaconf import DictConfig
from script_support.cli import exit_on_help
from tqdm import tqdm

from aptrl_torchrl.analysis.similarity import VARIANTS, TaskModels, TrainConfig, similarity
from aptrl_torchrl.tasks import LEVELS

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FAMILIES = {
    "halfcheetah-damping": "halfcheetah/damping",
    "halfcheetah-reward": "halfcheetah/reward",
    "ant": "ant/legs",
    "humanoid": "humanoid/body",
}


def plot(table: dict[str, tuple[float, float]], title: str, path: str) -> None:
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.5))
    targets = list(table)
    for ax, index, name in ((axes[0], 0, "dynamics Xi^P"), (axes[1], 1, "reward Xi^R")):
        ax.bar(range(len(targets)), [table[t][index] for t in targets], color="tab:blue")
        ax.set_xticks(range(len(targets)), targets)
        ax.set_title(name)
        ax.set_ylabel("mean L2 error")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


@hydra.main(config_path="config", config_name="similarity", version_base=None)
def main(cfg: DictConfig) -> None:
    if cfg.family not in FAMILIES:
        raise ValueError(f"Unknown family {cfg.family!r}; choose one of {list(FAMILIES)}.")
    torch.set_num_threads(cfg.threads)
    prefix = FAMILIES[cfg.family]
    config = TrainConfig(**cfg.train, seed=cfg.seed, device=cfg.device)
    models = {}
    for level in tqdm(LEVELS, desc=f"fitting {prefix} models"):
        models[level] = TaskModels.fit(f"{prefix}/{level}", cfg.transitions, cfg.seed, config)
    print(f"{prefix}: m={cfg.transitions} random transitions per task, seed {cfg.seed}")
    print(f"{'target':<8}" + "".join(f"{v + ' P':>15}{v + ' R':>15}" for v in VARIANTS))
    table, rows = {}, {}
    for level in LEVELS[1:]:
        row = {v: similarity(models["source"], models[level], v) for v in VARIANTS}
        table[level], rows[level] = row[cfg.variant], row
        print(f"{level:<8}" + "".join(f"{p:>15.4f}{r:>15.4f}" for p, r in row.values()))
    plot(table, f"{prefix}: similarity to the source ({cfg.variant})", cfg.plot)
    print(f"bar plot: {cfg.plot}")
    if cfg.csv:
        write_table(rows, cfg.family, prefix, cfg.seed, cfg.csv)
        print(f"table: {cfg.csv}")


def write_table(
    rows: dict[str, dict[str, tuple[float, float]]], family: str, prefix: str, seed: int, path
) -> None:
    """Every target's Xi^P and Xi^R in every variant, one CSV row each (atomic write)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = ["family,task,target,seed,variant,xi_p,xi_r"]
    for level, row in rows.items():
        lines += [
            f"{family},{prefix}/{level},{level},{seed},{v},{p!r},{r!r}" for v, (p, r) in row.items()
        ]
    tmp = path.with_suffix(".tmp")
    tmp.write_text("\n".join(lines) + "\n")
    tmp.replace(path)


if __name__ == "__main__":
    exit_on_help("similarity", __doc__)
    main()
