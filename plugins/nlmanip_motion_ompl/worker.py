"""The planner's worker process: OMPL's `solve()` holds the GIL and writes to C stdout, so
planning runs in a separate, persistent (warm) process with its stdout silenced and its stderr
in a log file (`PlannerWorker.log_path`, named by the errors).

The worker is `python -m nlmanip_motion_ompl.worker` (a fresh interpreter: no inherited
pybullet clients or threads, and `ps` names it), started on first use and reused; requests
and plans cross as pickles over a socket pair, typed errors intact. Every way a call can end
badly leaves no process behind: past the limit the worker is killed (`PlanningTimeout`);
`close()` from another thread kills it mid-plan (`PlanningCancelled`); a worker that dies or
raises something untyped is reaped and reported as a bug (`WorkerCrashed`). The next call
starts a fresh worker. A worker whose parent died exits by itself.
"""

from __future__ import annotations

import contextlib
import functools
import os
import subprocess
import sys
import threading
import time
import traceback
from collections.abc import Mapping
from multiprocessing.connection import Connection
from pathlib import Path

from nlmanip.config import PlanningLimits, Settings
from nlmanip.errors import NlmanipError, PlanningCancelled, PlanningTimeout
from nlmanip.scene import Scene
from nlmanip.stages.motion import MotionPlan, MotionRequest
from nlmanip_motion_ompl import spawn

#: A worker asked to stop between requests gets this long before it is killed [s].
STOP_GRACE_S = 2.0
#: How often a worker checks that its parent is still alive [s].
PARENT_CHECK_S = 1.0


class WorkerCrashed(RuntimeError):
    """The planner's worker died or raised an untyped exception (a bug: the message says
    where); the pipeline reports it as `StageFailed`."""


class PlannerWorker:
    """A warm planning process for one strategy (`integrated` or `decoupled`).

    `call` runs one request at a time; `close` may come from any thread, also mid-call.
    """

    def __init__(self, strategy: str, log_dir: Path | None = None) -> None:
        self.strategy = strategy
        self._log_dir = log_dir
        self._process: subprocess.Popen[bytes] | None = None
        self._conn: Connection | None = None
        self._calls = threading.Lock()
        self._state = threading.Condition()
        self._busy = False
        self._cancelled = False

    @functools.cached_property
    def log_path(self) -> Path:
        """The worker's stderr, rewritten at each start (`NLMANIP_CACHE` by default); the
        settings are read when a worker first starts, not whenever a planner is built."""
        return spawn.log_path(self.strategy, self._log_dir or Settings.load().paths.cache)

    @property
    def pid(self) -> int | None:
        """The worker's process id while one runs (for resource checks)."""
        process = self._process
        return process.pid if process is not None else None

    def warm_up(self, components: Mapping[str, str], scene: Scene | None = None) -> None:
        """Start the worker now and have it build the pipeline, capability map and reach
        grid for `components`, and the world of `scene`, while the caller parses: no answer
        comes back for it."""
        if not self._calls.acquire(blocking=False):
            return  # planning already: it is warm
        try:
            with self._state:
                _, conn = self._ensure()
            with contextlib.suppress(OSError):
                conn.send(("warm", dict(components), scene))
        finally:
            self._calls.release()

    def call(self, request: MotionRequest) -> MotionPlan:
        limit_s = (request.limits or PlanningLimits()).timeout_s
        with self._calls:
            with self._state:
                process, conn = self._ensure()
                self._busy, self._cancelled = True, False
            try:
                return self._exchange(process, conn, request, limit_s)
            finally:
                with self._state:
                    self._busy = False
                    self._state.notify_all()

    def _exchange(
        self,
        process: subprocess.Popen[bytes],
        conn: Connection,
        request: MotionRequest,
        limit_s: float,
    ) -> MotionPlan:
        try:
            conn.send(request)
            answered = conn.poll(limit_s)
            reply = conn.recv() if answered else None
        except (EOFError, OSError):
            reply, answered = None, True
        except BaseException:
            # interrupted (Ctrl-C): the worker would answer this request to the next one
            self._discard(process, conn)
            raise
        if reply is None:
            self._discard(process, conn)
            if self._cancelled:
                raise PlanningCancelled(self.strategy)
            if not answered:
                raise PlanningTimeout(self.strategy, limit_s)
            raise WorkerCrashed(
                f"the {self.strategy} planner's worker died ({_how(process.returncode)}); "
                f"its stderr is in {self.log_path}"
            )
        kind, payload = reply
        if kind == "plan":
            plan: MotionPlan = payload
            return plan
        if kind == "error":
            error: NlmanipError = payload
            raise error
        # an untyped exception may have left the solver half-built: start afresh next time
        self._discard(process, conn)
        raise WorkerCrashed(
            f"the {self.strategy} planner's worker failed (its stderr is in {self.log_path}):"
            f"\n{payload}"
        )

    def _ensure(self) -> tuple[subprocess.Popen[bytes], Connection]:
        if self._process is not None and self._conn is not None:
            if self._process.poll() is None:
                return self._process, self._conn
            self._discard(self._process, self._conn)
        # one started ahead of us (`nlmanip_prestart`) has been booting meanwhile
        early = spawn.adopt(self.strategy) if self._log_dir is None else None
        process, conn = early or spawn.spawn(self.strategy, self.log_path)
        self._process, self._conn = process, conn
        return process, conn

    def _discard(self, process: subprocess.Popen[bytes], conn: Connection) -> None:
        """Kill and reap `process`, close `conn`; forget them if they are still current."""
        process.kill()
        process.wait()
        conn.close()
        with self._state:
            if self._process is process:
                self._process, self._conn = None, None

    def close(self) -> None:
        """Stop the worker: politely between calls; mid-call (another thread) by killing it,
        returning once the calling thread has reaped it and raised `PlanningCancelled`."""
        with self._state:
            if self._busy:
                self._cancelled = True
                if self._process is not None:
                    self._process.kill()
                self._state.wait_for(lambda: not self._busy, timeout=STOP_GRACE_S)
                return
            process, conn = self._process, self._conn
            self._process, self._conn = None, None
        if process is None or conn is None:
            return
        with contextlib.suppress(OSError):
            conn.send(None)
        try:
            process.wait(timeout=STOP_GRACE_S)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
        conn.close()


# --- inside the worker ---------------------------------------------------------------------


def _serve(conn: Connection, strategy: str) -> None:
    try:
        from nlmanip_motion_ompl.solve import Solver

        solver = Solver(strategy)
    except Exception:
        conn.send(("bug", traceback.format_exc()))
        return
    while True:
        try:
            request = conn.recv()
        except (EOFError, OSError):
            return
        if request is None:
            return
        if isinstance(request, tuple) and request[0] == "warm":
            # a head start only, never answered: a failure shows in the plan that follows
            with contextlib.suppress(Exception):
                solver.warm(request[1], request[2])
            continue
        try:
            conn.send(("plan", solver.solve(request)))
        except NlmanipError as exc:
            conn.send(("error", exc))
        except Exception:
            conn.send(("bug", traceback.format_exc()))


def _exit_when_orphaned(parent: int) -> None:
    """A parent killed mid-plan cannot stop its worker; the worker notices and exits.
    (A thread, not PR_SET_PDEATHSIG: that fires when the spawning *thread* ends, and the
    app spawns from short-lived threads.)"""
    while os.getppid() == parent:
        time.sleep(PARENT_CHECK_S)
    os._exit(0)


def _how(returncode: int | None) -> str:
    if returncode is not None and returncode < 0:
        return f"killed by signal {-returncode}"
    return f"exit status {returncode}"


def main(argv: list[str]) -> None:
    strategy, fd, parent = argv[0], int(argv[1]), int(argv[2])
    threading.Thread(target=_exit_when_orphaned, args=(parent,), daemon=True).start()
    with contextlib.suppress(KeyboardInterrupt):  # Ctrl-C reaches the whole process group
        _serve(Connection(fd), strategy)
    # nanobind reports OMPL's leaked types at interpreter exit; the worker just stops
    os._exit(0)


if __name__ == "__main__":
    main(sys.argv[1:])
