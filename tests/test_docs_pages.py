"""The documentation's generated pages match the configs they are generated from."""

from __future__ import annotations

import docs_pages  # trainers/ is on the path (conftest.py)
from script_support.config_docs import read_options


def test_the_committed_pages_are_what_the_configs_generate():
    assert docs_pages.stale_pages() == []


def test_an_option_is_read_with_its_default_and_its_whole_comment(tmp_path):
    """A nested key, a comment continued on the next lines, a '#' inside quotes, a section's
    own comment, and Hydra's keys left out."""
    config = tmp_path / "x.yaml"
    config.write_text(
        "# What this file is.\n"
        "defaults:\n  - off_policy\n"
        "loss:  # the loss\n"
        "  beta: advantage   # exp(A_S - A_T)\n"
        "                    # or a float\n"
        "  name: 'a # b'     # quoted\n"
        "hydra:\n  run:\n    dir: x\n"
    )
    header, options = read_options(config)
    assert header == ["What this file is."]
    assert [(o.key, o.default, " ".join(o.comment)) for o in options] == [
        ("loss", "", "the loss"),
        ("loss.beta", "advantage", "exp(A_S - A_T) or a float"),
        ("loss.name", "'a # b'", "quoted"),
    ]
