"""The config files' options as their comments document them: the one reader behind the
scripts' `--help` (`cli.exit_on_help`) and the generated options reference
(`trainers/docs_pages.py`)."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

KEY = re.compile(r"^(?P<indent> *)(?P<key>[A-Za-z_][\w.]*):(?P<rest>.*)$")
SKIPPED = ("defaults", "hydra")  # Hydra's own keys


@dataclass
class Option:
    """One documented option of a config file."""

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
