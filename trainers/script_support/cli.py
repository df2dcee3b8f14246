"""The scripts' command line: one-line errors, `--help` from the config files' comments, and
positional arguments for the analysis scripts."""

from __future__ import annotations

import functools
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import hydra
from omegaconf import DictConfig

from aptrl_torchrl.run.driver import NonFiniteLossError
from aptrl_torchrl.tasks import list_tasks

from .config_docs import read_options
from .run_folders import _remove_if_unused, output_folder
from .typed_settings import ConfigError


def script(main: Callable[[DictConfig], Any]) -> Callable[[DictConfig], Any]:
    """Wrap a script's main: a bad config, source or task exits with one line (`error: ...`),
    and a run folder with no evaluation in it is removed, so a failed start leaves nothing."""

    @functools.wraps(main)
    def wrapper(cfg: DictConfig) -> Any:
        folder = output_folder()
        try:
            return main(cfg)
        except (ValueError, FileNotFoundError, FileExistsError, NonFiniteLossError) as error:
            _remove_if_unused(folder)
            raise SystemExit(f"error: {error}") from None
        except Exception:
            _remove_if_unused(folder)
            raise

    return wrapper


CONFIG_DIR = Path(__file__).resolve().parents[1] / "config"


def _documented_keys(path: Path) -> list[str]:
    """`key = default  # comment` lines of a config file's options (`config_docs`), keys
    dotted by their sections."""
    _, options = read_options(path)
    return [
        f"  {o.key} = {o.default}" + (f"    # {' '.join(o.comment)}" if o.comment else "")
        for o in options
        if o.default
    ]


def exit_on_help(config_name: str, description: str) -> None:
    """`--help`: the script's description, every option with its default and comment (from
    the config files, the shared ones first), and the valid task names; then exit."""
    if not {"--help", "-h"} & set(sys.argv[1:]):
        return
    config = CONFIG_DIR / f"{config_name}.yaml"
    files = [config]
    if "- off_policy" in config.read_text():
        files.insert(0, CONFIG_DIR / "off_policy.yaml")
    print(description.strip(), "\n\nOptions (key=value; defaults shown):")
    for path in files:
        print(f"from {path.relative_to(CONFIG_DIR.parent)}:")
        print("\n".join(_documented_keys(path)))
    text = "".join(path.read_text() for path in files)
    groups = {
        "preset": " | ".join(p.stem for p in sorted((CONFIG_DIR / "preset").glob("*.yaml"))),
        "tasks": " | ".join(p.stem for p in sorted((CONFIG_DIR / "tasks").glob("*.yaml"))),
        "experiment": " | ".join(
            p.stem for p in sorted((CONFIG_DIR / "experiment").glob("*.yaml"))
        ),
    }
    shown = [f"{group}={names}" for group, names in groups.items() if f"- {group}:" in text]
    if shown:
        print("\n" + "; ".join(shown))
    if "\ntask:" in text:
        print("\nTasks: " + ", ".join(list_tasks()) + ", or any gymnasium env id.")
    raise SystemExit(0)


def positional_argument(key: str, many: bool = False) -> None:
    """Accept `script.py VALUE` for `script.py key=VALUE` (with `many`: every leading value,
    as `key=[...]`): arguments that are no override (no `=`) and no flag."""
    values = []
    while len(sys.argv) > 1 + len(values) and _positional(sys.argv[1 + len(values)]):
        values.append(sys.argv[1 + len(values)])
        if not many:
            break
    if values:
        quoted = ",".join("'" + v.replace("'", "\\'") + "'" for v in values)
        sys.argv[1 : 1 + len(values)] = [f"{key}=[{quoted}]" if many else f"{key}={quoted}"]


def input_folder(cfg: DictConfig, script: str, what: str) -> Path:
    """`cfg.folder` (an analysis script's input, relative to the launch directory): refused
    with a one-line hint when missing or not a folder."""
    if cfg.folder is None:
        raise ConfigError(f"give {what}: python trainers/{script}.py <folder>.")
    folder = Path(hydra.utils.to_absolute_path(cfg.folder))
    if not folder.is_dir():
        raise ConfigError(f"folder={cfg.folder}: no such folder.")
    return folder


def _positional(argument: str) -> bool:
    return "=" not in argument and not argument.startswith("-")
