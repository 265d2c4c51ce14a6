"""Processes as /proc shows them (no psutil): what a test left behind, and how much memory."""

from __future__ import annotations

import os
import time
from dataclasses import dataclass
from pathlib import Path

#: The planner's worker names itself on its command line (`python -m nlmanip_motion_ompl.worker`).
WORKER_MODULE = "nlmanip_motion_ompl.worker"


@dataclass(frozen=True)
class Proc:
    pid: int
    ppid: int
    state: str
    cmdline: str


def processes() -> list[Proc]:
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
            cmdline = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except OSError:  # it ended while we looked
            continue
        # the command name in parentheses may itself hold spaces and parentheses
        fields = stat[stat.rindex(")") + 2 :].split()
        found.append(Proc(int(entry.name), int(fields[1]), fields[0], cmdline.strip()))
    return found


def left_behind(parent: int | None = None) -> list[Proc]:
    """Children of `parent` (default: this process), zombies included, and every planner
    worker `parent` started, wherever it was reparented to (its command line ends with the
    pid of the process that started it)."""
    parent = os.getpid() if parent is None else parent
    return [p for p in processes() if p.ppid == parent or _worker_of(p, parent)]


def workers_of(parent: int) -> list[Proc]:
    return [p for p in processes() if _worker_of(p, parent)]


def _worker_of(proc: Proc, parent: int) -> bool:
    return WORKER_MODULE in proc.cmdline and proc.cmdline.split()[-1] == str(parent)


def wait_until_none_left(parent: int | None = None, timeout_s: float = 5.0) -> list[Proc]:
    """What is still left after `timeout_s` (an empty list as soon as nothing is)."""
    deadline = time.monotonic() + timeout_s
    while True:
        left = left_behind(parent)
        if not left or time.monotonic() > deadline:
            return left
        time.sleep(0.05)


def rss_mb(pid: int | str = "self") -> float:
    """Resident set size (`VmRSS`) of a process [MB]."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    raise LookupError(f"/proc/{pid}/status has no VmRSS")
