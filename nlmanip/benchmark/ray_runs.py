"""The planning bench's runs spread over Ray workers (`nlmanip bench --executor ray`).

Each worker is a Ray actor holding one warm `PlanningBench` — its own pipeline, a motion
worker per planner and its own pybullet clients — warmed exactly as the local bench warms
(the decoupled grasp database is built with its fixed seed). The driver feeds it one
(layout, planner) run at a time until the batch is done, so a slow run never holds up the
others. A run grounds afresh and RRT is bounded by iterations, so its result does not depend
on which worker ran it or what that worker ran before: a seed gives the same plans and
physics outcomes as `--executor local`, whatever the number of workers (on one machine type).

Faults: a worker that dies (killed, out of memory) loses only the run it had; that run is
retried once on another worker, and if it is lost again (or no worker is left) it is
reported as a failed run whose message says why. Ctrl+C stops the batch; every actor is
killed and a private local Ray shut down by the caller (`RayCluster`).
"""

from __future__ import annotations

import contextlib
import os
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from nlmanip.benchmark.executors import PlannedBatch
from nlmanip.benchmark.options import BenchOptions
from nlmanip.benchmark.planning import PlanningBench, PlanningRun, progress_line
from nlmanip.benchmark.workload import Layout
from nlmanip.config import Settings
from nlmanip.ray_cluster import RayCluster

#: How many times a run lost with its worker is handed to another worker.
RETRIES = 1


class BenchWorker:
    """A Ray actor: one warm planning bench, running what it is given."""

    def __init__(
        self, settings: Settings, scene: str, planners: tuple[str, ...], attempts: int
    ) -> None:
        from nlmanip.pipeline import Pipeline

        self.pipe = Pipeline(settings)
        self.scene = self.pipe.scene(scene)
        self.bench = PlanningBench(self.pipe, planners, attempts)

    def warm(self) -> int:
        """Start the motion workers and fill the caches; the process id (for fault tests)."""
        self.bench.warm(self.scene)
        self.bench.start_q(self.scene)
        return os.getpid()

    def run(self, layout: Layout, planner: str, physics: bool) -> PlanningRun:
        return self.bench.run_one(layout, planner, physics)

    def close(self) -> None:
        self.bench.close()
        self.pipe.close()


@dataclass(frozen=True)
class _Unit:
    layout: Layout
    planner: str
    tries: int = 0


def run_on_ray(
    cluster: RayCluster,
    settings: Settings,
    options: BenchOptions,
    cases: Sequence[Layout],
    progress: Callable[[str], None],
    workers: int | None = None,
    on_started: Callable[[list[int]], None] | None = None,
) -> PlannedBatch:
    """Every (layout, planner) run of `cases` on `workers` actors (default: one per CPU
    of the cluster). `on_started` hears the workers' process ids once they are warm."""
    ray = cluster.ray
    count = max(1, min(workers or cluster.cpus(), len(cases) * len(options.planners)))
    actor_class = ray.remote(num_cpus=1, max_restarts=0)(BenchWorker)
    actors = [
        actor_class.remote(settings, options.scene, tuple(options.planners), options.attempts)
        for _ in range(count)
    ]
    try:
        progress(f"warming {count} Ray workers: {', '.join(options.planners)} each")
        pids = ray.get([a.warm.remote() for a in actors])
        if on_started is not None:
            on_started(list(pids))
        runs, lost = _feed(ray, actors, cases, options, progress)
    finally:
        _stop(ray, actors)
    order = list(options.planners)
    ordered = sorted(runs, key=lambda r: (r.layout, order.index(r.planner)))
    return PlannedBatch(tuple(ordered), count, lost)


def _feed(
    ray: Any,
    actors: list[Any],
    cases: Sequence[Layout],
    options: BenchOptions,
    progress: Callable[[str], None],
) -> tuple[list[PlanningRun], int]:
    units = deque(_Unit(c, p) for c in cases for p in options.planners)
    idle = list(actors)
    running: dict[Any, tuple[Any, _Unit]] = {}
    runs: list[PlanningRun] = []
    lost = 0
    while units or running:
        while idle and units:
            actor, unit = idle.pop(0), units.popleft()
            running[actor.run.remote(unit.layout, unit.planner, options.physics)] = (actor, unit)
        if not running:  # every worker is gone: what is left cannot run
            runs += [_lost(u, "no Ray worker is left to run it") for u in units]
            break
        (ref,), _ = ray.wait(list(running), num_returns=1)
        actor, unit = running.pop(ref)
        try:
            run = ray.get(ref)
        except ray.exceptions.RayActorError as exc:
            lost += 1
            cause = f"its Ray worker died ({type(exc).__name__})"
            if unit.tries < RETRIES:
                progress(f"layout {unit.layout.index:3d} {unit.planner}: {cause}; retrying")
                units.appendleft(_Unit(unit.layout, unit.planner, unit.tries + 1))
            else:
                runs.append(_lost(unit, f"{cause}, also on the retry"))
            continue
        except ray.exceptions.RayTaskError as exc:  # a bug in the run: the worker lives on
            idle.append(actor)
            runs.append(_lost(unit, f"it raised {exc.cause!r}" if exc.cause else str(exc)))
            continue
        idle.append(actor)
        runs.append(run)
        progress(progress_line(unit.layout, [run]))
    return runs, lost


def _lost(unit: _Unit, why: str) -> PlanningRun:
    return PlanningRun(
        unit.layout.index,
        unit.layout.instruction,
        unit.planner,
        False,
        "worker",
        0.0,
        exit_status=1,
        error_type="WorkerLost",
        error_message=f"the run was not finished: {why}",
    )


def _stop(ray: Any, actors: list[Any]) -> None:
    """Close each live worker (its motion workers with it), then kill what is left."""
    closing = [a.close.remote() for a in actors]
    # best effort: the kill below ends every actor anyway
    with contextlib.suppress(Exception):
        ray.wait(closing, num_returns=len(closing), timeout=10.0)
    for actor in actors:
        ray.kill(actor)
