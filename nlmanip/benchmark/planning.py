"""Integrated vs decoupled planning on the same layouts, each planner's worker warm.

Per layout the instruction is parsed and grounded once (both planners get the same tasks,
goals and seed), then each planner plans it; with `physics` each plan found is also executed
in a fresh pybullet world and judged against the contract's end states, with the same
observe-and-replan loop as `nlmanip plan --attempts` (`nlmanip.recovery`): a run counts its
first attempt and its final outcome. The order of the planners alternates from layout to
layout so neither always runs on the warmer caches.
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

from nlmanip.benchmark.options import PLANNERS
from nlmanip.benchmark.workload import PAPER_INSTRUCTIONS, Layout
from nlmanip.config import DEFAULT_ATTEMPTS
from nlmanip.errors import NlmanipError
from nlmanip.instruction import tasks_of
from nlmanip.recovery import execute_with_recovery
from nlmanip.stages.ground import GroundResult
from nlmanip.stages.motion import MotionPlan, MotionRequest, TaskGoal

if TYPE_CHECKING:
    from nlmanip.pipeline import Pipeline
    from nlmanip.scene import Scene


@dataclass(frozen=True)
class PlanningRun:
    """One planner on one layout.

    `stage` is where the run ended: `ground` (failed before any planner ran — the same for
    every planner), `motion` (planner failed), `physics` (plan found, execution failed) or
    `done`. `planning_s` is the planner's wall time for the request (None if it never ran);
    `ground_s` parse + grounding + goal sampling, shared by the planners of the layout.
    """

    layout: int
    instruction: str
    planner: str
    planned: bool
    stage: str
    ground_s: float
    planning_s: float | None = None
    steps: int = 0
    exit_status: int = 0
    error_type: str | None = None
    error_message: str | None = None
    physics_success: bool | None = None
    physics_failure: str | None = None
    physics_s: float | None = None
    #: With physics: whether the first attempt succeeded, how many ran, and the seconds of
    #: simulated time they stepped through (for the real-time factor).
    physics_first_success: bool | None = None
    attempts: int = 0
    simulated_s: float = 0.0
    #: `MotionPlan.digest()` of the first plan: equal digests, equal plans to the last bit.
    plan_digest: str | None = None
    #: Scene-independent grasps the first plan had planned, and read back from the grasp
    #: store: how warm the caches were that `planning_s` was measured with.
    grasps_planned: int = 0
    grasps_reused: int = 0
    #: Grasps the first plan tried in physics (`grasp_checker`), and the part of
    #: `planning_s` they took [s]: reported apart, as the planning-speed target excludes it.
    grasp_checks: int = 0
    grasp_check_s: float = 0.0

    @property
    def pipeline_s(self) -> float | None:
        """Parse → trajectory, physics excluded (the issue's planning-speed target)."""
        return None if self.planning_s is None else self.ground_s + self.planning_s


class PlanningBench:
    """The planners' pipelines, built once and warmed, then run over layouts."""

    def __init__(
        self, base: Pipeline, planners: Sequence[str] = PLANNERS, attempts: int = DEFAULT_ATTEMPTS
    ) -> None:
        from nlmanip.pipeline import Pipeline

        self.base = base
        self.attempts = attempts
        # one pipeline per planner: each builds only its motion component and keeps its
        # own warm worker, while parsing and grounding stay in `base`
        self.pipes = {
            name: Pipeline(base.settings.with_components(motion=name)) for name in planners
        }
        self._start_q: tuple[float, ...] | None = None

    def start_q(self, scene: Scene) -> tuple[float, ...]:
        # the arm's home configuration does not depend on where the objects stand
        if self._start_q is None:
            world = self.base.world(scene)
            try:
                self._start_q = tuple(float(v) for v in world.arm_q())
            finally:
                world.close()
        return self._start_q

    def warm(self, scene: Scene) -> None:
        """Start every worker and fill its caches (capability map, clouds, the decoupled
        planner's grasp database of every object) with one plan each, timed by nobody."""
        ground = self.base.ground(PAPER_INSTRUCTIONS[0], scene)
        for pipe in self.pipes.values():
            pipe.warm_up(scene)
            # a failed warm-up plan has still started the worker and filled its caches
            with contextlib.suppress(NlmanipError):
                pipe.plan_motion(self._request(pipe, scene, tasks_of(ground), 0))

    def run(
        self,
        layouts: Sequence[Layout],
        physics: bool = False,
        progress: Callable[[str], None] | None = None,
    ) -> list[PlanningRun]:
        runs: list[PlanningRun] = []
        names = list(self.pipes)
        for layout in layouts:
            order = names if layout.index % 2 == 0 else names[::-1]
            layout_runs = self._layout(layout, order, physics)
            runs.extend(sorted(layout_runs, key=lambda r: names.index(r.planner)))
            if progress is not None:
                progress(progress_line(layout, layout_runs))
        return runs

    def run_one(self, layout: Layout, planner: str, physics: bool = False) -> PlanningRun:
        """One planner on one layout, grounded afresh: the unit a distributed bench hands
        to a worker. Its result depends on nothing run before in this process."""
        return self._layout(layout, [planner], physics)[0]

    def close(self) -> None:
        for pipe in self.pipes.values():
            pipe.close()

    def _layout(self, layout: Layout, order: Sequence[str], physics: bool) -> list[PlanningRun]:
        start = time.perf_counter()
        try:
            ground = self.base.ground(layout.instruction, layout.scene, seed=layout.seed)
            tasks = tasks_of(ground)
        except NlmanipError as exc:
            ground_s = time.perf_counter() - start
            return [
                PlanningRun(
                    layout.index,
                    layout.instruction,
                    name,
                    False,
                    "ground",
                    ground_s,
                    exit_status=exc.exit_status,
                    error_type=type(exc).__name__,
                    error_message=exc.message,
                )
                for name in order
            ]
        ground_s = time.perf_counter() - start
        return [self._plan(layout, name, ground, tasks, ground_s, physics) for name in order]

    def _plan(
        self,
        layout: Layout,
        name: str,
        ground: GroundResult,
        tasks: tuple[TaskGoal, ...],
        ground_s: float,
        physics: bool,
    ) -> PlanningRun:
        pipe = self.pipes[name]
        request = self._request(pipe, layout.scene, tasks, layout.seed)
        start = time.perf_counter()
        try:
            plan = pipe.plan_motion(request)
        except NlmanipError as exc:
            return PlanningRun(
                layout.index,
                layout.instruction,
                name,
                False,
                "motion",
                ground_s,
                time.perf_counter() - start,
                exit_status=exc.exit_status,
                error_type=type(exc).__name__,
                error_message=exc.message,
            )
        planning_s = time.perf_counter() - start
        run = PlanningRun(
            layout.index,
            layout.instruction,
            name,
            True,
            "done",
            ground_s,
            planning_s,
            steps=len(plan.steps),
            plan_digest=plan.digest(),
            grasps_planned=int(plan.details.get("grasps_planned", 0)),
            grasps_reused=int(plan.details.get("grasps_reused", 0)),
            grasp_checks=int(plan.details.get("grasp_checks", 0)),
            grasp_check_s=float(plan.details.get("grasp_check_s", 0.0)),
        )
        if not physics:
            return run
        return self._execute(run, layout, ground, tasks, plan)

    def _execute(
        self,
        run: PlanningRun,
        layout: Layout,
        ground: GroundResult,
        tasks: tuple[TaskGoal, ...],
        plan: MotionPlan,
    ) -> PlanningRun:
        """The plan in physics, and the planner's replans after a slip (`nlmanip.recovery`),
        as `nlmanip plan --attempts` runs them; `physics_s` is the physics' wall time."""
        execution = execute_with_recovery(
            self.base,
            layout.scene,
            ground,
            tasks,
            layout.seed,
            self.attempts,
            first_plan=plan,
            planner=self.pipes[run.planner],
        )
        outcome = execution.simulation
        first = execution.attempts[0]
        success = outcome is not None and outcome.success and execution.error is None
        failure = None if success else (execution.attempts[-1].failure or "physics failed")
        status = execution.error.exit_status if execution.error else (0 if success else 4)
        return replace(
            run,
            stage="done" if success else "physics",
            exit_status=status,
            physics_success=success,
            physics_failure=failure,
            physics_s=execution.timings_s["simulate"],
            physics_first_success=first.succeeded,
            attempts=len(execution.attempts),
            simulated_s=sum(a.simulation.simulated_s for a in execution.attempts if a.simulation),
        )

    def _request(
        self, pipe: Pipeline, scene: Scene, tasks: tuple[TaskGoal, ...], seed: int
    ) -> MotionRequest:
        components = dict(pipe.settings.components)
        return MotionRequest(scene, tasks, self.start_q(scene), components, seed)


def progress_line(layout: Layout, runs: Sequence[PlanningRun]) -> str:
    parts = []
    for r in runs:
        verdict = "ok" if r.planned else (r.error_type or "failed")
        if r.physics_success is False:
            verdict = "physics failed"
        took = f" {r.planning_s:.2f} s" if r.planning_s is not None else ""
        parts.append(f"{r.planner} {verdict}{took}")
    return f"layout {layout.index:3d} {layout.instruction!r}: " + ", ".join(parts)
