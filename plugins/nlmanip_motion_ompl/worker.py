"""The planner's worker process: OMPL's `solve()` holds the GIL and writes to C stdout, so
planning runs in a separate, persistent (warm) process with its output silenced.

The worker is spawned, not forked (no inherited pybullet clients or threads), on first use
and reused; requests and plans cross as pickles over a pipe, typed errors intact. A worker
that dies is reported as a bug and replaced on the next call.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import sys
import traceback
from multiprocessing.connection import Connection
from typing import Any

from nlmanip.errors import NlmanipError
from nlmanip.stages.motion import MotionPlan, MotionRequest

#: Longest a single request may take before the worker is considered hung [s].
HARD_TIMEOUT_S = 300.0


class WorkerCrashed(RuntimeError):
    """The planner's worker died or hung (a bug: the traceback says where)."""


class PlannerWorker:
    """A warm planning process for one strategy (`integrated` or `decoupled`)."""

    def __init__(self, strategy: str) -> None:
        self.strategy = strategy
        self._process: Any = None
        self._conn: Connection | None = None

    def call(self, request: MotionRequest) -> MotionPlan:
        conn = self._ensure()
        conn.send(request)
        if not conn.poll(HARD_TIMEOUT_S + request.time_budget_s):
            self.close()
            raise WorkerCrashed(f"the planner worker did not answer in {HARD_TIMEOUT_S:.0f} s")
        try:
            kind, payload = conn.recv()
        except EOFError:
            self.close()
            raise WorkerCrashed("the planner worker died") from None
        if kind == "plan":
            plan: MotionPlan = payload
            return plan
        if kind == "error":
            raise payload
        raise WorkerCrashed(f"the planner worker failed:\n{payload}")

    def _ensure(self) -> Connection:
        if self._process is not None and self._process.is_alive() and self._conn is not None:
            return self._conn
        context = multiprocessing.get_context("spawn")
        parent, child = context.Pipe()
        self._process = context.Process(
            target=_serve, args=(child, self.strategy), daemon=True, name="nlmanip-planner"
        )
        # a TUI replaces sys.stdout/stderr with objects whose fileno() is not a file, and
        # multiprocessing hands those numbers to the child: start it with the real streams
        saved = sys.stdout, sys.stderr
        sys.stdout, sys.stderr = sys.__stdout__, sys.__stderr__
        try:
            self._process.start()
        finally:
            sys.stdout, sys.stderr = saved
        child.close()
        self._conn = parent
        return parent

    def close(self) -> None:
        if self._conn is not None:
            with contextlib.suppress(BrokenPipeError, OSError):
                self._conn.send(None)
            self._conn.close()
        if self._process is not None and self._process.pid is not None:
            self._process.join(timeout=2)
            if self._process.is_alive():
                self._process.kill()
        self._process, self._conn = None, None


def _serve(conn: Connection, strategy: str) -> None:
    _silence_c_output()
    from nlmanip_motion_ompl.solve import Solver

    solver = Solver(strategy)
    while True:
        try:
            request = conn.recv()
        except EOFError:
            break
        if request is None:
            break
        try:
            conn.send(("plan", solver.solve(request)))
        except NlmanipError as exc:
            conn.send(("error", exc))
        except Exception:
            conn.send(("bug", traceback.format_exc()))
    # nanobind reports OMPL's leaked types at interpreter exit; the worker just stops
    os._exit(0)


def _silence_c_output() -> None:
    """Point the process's C-level stdout and stderr at /dev/null (OMPL and pybullet print)."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    os.dup2(devnull, 2)
    os.close(devnull)
