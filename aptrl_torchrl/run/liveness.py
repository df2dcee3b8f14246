"""Whether a run whose `summary.json` says ``"running"`` is alive.

While a run trains, its summary records the process id, the host and a heartbeat time (at
its start and at every evaluation). A run killed with SIGKILL never writes its final status,
so ``"running"`` alone cannot tell it from a live one: on the same host its process is gone,
and elsewhere its heartbeat stops.
"""

from __future__ import annotations

import os
import socket
import time
from typing import Any

STALE_AFTER_S = 3600.0  # a heartbeat older than this, from another host: dead


def running_marker() -> dict[str, Any]:
    """The summary fields of a live run: status, process id, host and heartbeat time."""
    return {
        "status": "running",
        "pid": os.getpid(),
        "host": socket.gethostname(),
        "heartbeat": time.time(),
    }


def _process_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # exists, owned by someone else
        return True
    return True


def run_status(
    summary: dict[str, Any], now: float | None = None, stale_after: float = STALE_AFTER_S
) -> str:
    """The summary's status, with ``"running"`` checked: ``"dead"`` when its process is gone
    (this host) or its heartbeat is older than `stale_after` seconds (another host);
    ``"unknown"`` for a running summary without a marker (written before markers existed)."""
    status = summary.get("status", "completed")
    if status != "running":
        return status
    pid, host, heartbeat = summary.get("pid"), summary.get("host"), summary.get("heartbeat")
    if pid is not None and host == socket.gethostname():
        return "running" if _process_alive(int(pid)) else "dead"
    if heartbeat is None:
        return "unknown"
    now = time.time() if now is None else now
    return "running" if now - float(heartbeat) < stale_after else "dead"
