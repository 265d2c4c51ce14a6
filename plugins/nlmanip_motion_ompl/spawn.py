"""Starting the planner's worker process, and starting it early.

`spawn` is the one way a worker starts (`PlannerWorker` calls it on first use). `prestart`
starts one before the pipeline exists (the `nlmanip_prestart` hook, first thing in `nlmanip
plan`): it boots — imports, capability map — in parallel with the caller's own imports and
parsing, and the planner built later `adopt`s it. This module imports nothing heavy, so the
hook costs the caller only the process start.
"""

from __future__ import annotations

import atexit
import contextlib
import os
import socket
import subprocess
import sys
import threading
from multiprocessing.connection import Connection
from pathlib import Path

#: Workers started ahead of their planner, by strategy, until one adopts them.
_EARLY: dict[str, tuple[subprocess.Popen[bytes], Connection]] = {}
_LOCK = threading.Lock()


def log_path(strategy: str, cache: Path) -> Path:
    """Where a worker's stderr goes: rewritten at each start, named by the errors."""
    return cache / f"motion-worker-{strategy}.log"


def spawn(strategy: str, log: Path) -> tuple[subprocess.Popen[bytes], Connection]:
    """A fresh worker for `strategy` (`python -m nlmanip_motion_ompl.worker`) and our end of
    its socket; its stdout (OMPL's C chatter) goes to /dev/null — never at a TUI's replaced
    sys.stdout — and its stderr (a plugin's warnings and logging, the plugin trace) to `log`."""
    ours, theirs = socket.socketpair()
    log.parent.mkdir(parents=True, exist_ok=True)
    with ours, theirs, log.open("wb") as err:
        # the child inherits only its end (pass_fds)
        process = subprocess.Popen(
            [
                sys.executable,
                "-P",
                "-m",
                "nlmanip_motion_ompl.worker",
                strategy,
                str(theirs.fileno()),
                str(os.getpid()),
            ],
            pass_fds=(theirs.fileno(),),
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=err,
        )
        conn = Connection(ours.detach())
    return process, conn


def prestart(strategy: str, cache: Path) -> None:
    """Start a worker for `strategy` now, for the planner built later to `adopt`."""
    with _LOCK:
        if strategy in _EARLY:
            return
        _EARLY[strategy] = spawn(strategy, log_path(strategy, cache))


def adopt(strategy: str) -> tuple[subprocess.Popen[bytes], Connection] | None:
    """The worker `prestart` started for `strategy`, if one is still running (once)."""
    with _LOCK:
        early = _EARLY.pop(strategy, None)
    if early is None:
        return None
    process, conn = early
    if process.poll() is not None:
        conn.close()
        return None
    return early


@atexit.register
def _stop_unadopted() -> None:
    """A command that ended before planning leaves no worker behind (one whose parent is gone
    would also exit by itself, a second later)."""
    with _LOCK:
        early = list(_EARLY.values())
        _EARLY.clear()
    for process, conn in early:
        with contextlib.suppress(OSError):
            conn.send(None)
        conn.close()
        try:
            process.wait(timeout=2.0)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
