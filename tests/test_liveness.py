"""`liveness.run_status`: a summary that says "running" is checked against its marker."""

from __future__ import annotations

import socket
import subprocess
import sys

from aptrl_torchrl.run.liveness import STALE_AFTER_S, run_status, running_marker


def test_a_running_summary_is_alive_only_while_its_marker_says_so():
    mine = running_marker()
    assert run_status(mine) == "running"  # this process
    finished = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                              capture_output=True, text=True, check=True)  # fmt: skip
    gone = {**mine, "pid": int(finished.stdout)}
    assert run_status(gone) == "dead"  # its process has exited
    elsewhere = {**mine, "host": socket.gethostname() + "-other"}
    beat = elsewhere["heartbeat"]
    assert run_status(elsewhere, now=beat + 60) == "running"
    assert run_status(elsewhere, now=beat + STALE_AFTER_S + 1) == "dead"
    assert run_status({"status": "running"}) == "unknown"  # no marker: cannot tell
    assert run_status({"status": "completed", "pid": 1}) == "completed"
    assert run_status({}) == "completed"  # the results' convention for a summary without one
