"""What a Ray batch may leave running: its local Ray's processes and the motion workers of
its actors. Tests compare these before and after a batch."""

from __future__ import annotations

import os
import time
from pathlib import Path

#: Processes a local Ray or one of its workers leaves behind when it is not shut down.
RAY_PROCESSES = ("raylet", "gcs_server", "ray::", "default_worker.py", "dashboard", "plasma")


def processes(*needles: str) -> dict[int, str]:
    found = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit() or int(entry.name) == os.getpid():
            continue
        try:
            cmd = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        if any(n in cmd for n in needles):
            found[int(entry.name)] = cmd
    return found


def left_running(pids: set[int], within_s: float = 15.0) -> dict[int, str]:
    """Those of `pids` still running after `within_s` (a worker whose parent died notices
    within a second, and finishes a plan it is in first)."""
    deadline = time.monotonic() + within_s
    while True:
        alive = {
            p: c for p, c in processes(*RAY_PROCESSES, "nlmanip_motion_ompl").items() if p in pids
        }
        if not alive or time.monotonic() > deadline:
            return alive
        time.sleep(0.5)
