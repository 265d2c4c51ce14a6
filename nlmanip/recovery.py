"""Closed-loop execution: run a plan, judge it, and after a slip observe and plan again.

The executor sees a drop, an unpressed trigger, a missed goal or an object not lifted; on such
a failure the run stops, takes the world as physics left it — the settled poses are the
robot's perception: it observes again and never assumes the planned pose — and plans the
instruction again from there, up to `attempts` tries in all (`CONTRACT.md`, `plan
--attempts`). A forbidden contact or a knocked-over bystander ends the run at once: trying
again would do the harm again. When a use grasp cannot be reached where the object stands,
an attempt turns it (`nlmanip.reorient`) and the next one uses it. `nlmanip plan`, the TUI
and `nlmanip bench --physics` all go through `execute_with_recovery`, so their first-attempt
and final counts mean the same.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

from nlmanip.config import DEFAULT_ATTEMPTS
from nlmanip.errors import NlmanipError, NoGraspFound
from nlmanip.judge import judge
from nlmanip.observation import observe
from nlmanip.reorient import Turn, may_turn, plan_turn, turn_failure
from nlmanip.scene import Scene
from nlmanip.set_down import simulate_looking
from nlmanip.stages.grasp import Grasp
from nlmanip.stages.ground import GroundResult
from nlmanip.stages.motion import MotionPlan, MotionRequest, TaskGoal
from nlmanip.stages.simulate import (
    InHand,
    PhysicsProgress,
    RobotState,
    RobotWorld,
    SimulationOutcome,
)
from nlmanip.stages.spatial import Viewpoint

if TYPE_CHECKING:
    from nlmanip.pipeline import Pipeline

#: Failures worth another try from where physics left things (`CONTRACT.md`).
RETRIED = ("dropped", "trigger not pressed", "missed the goal", "not lifted")
#: Failures that say the grasp itself did not work: the object left the hand or was never
#: lifted, or the trigger finger missed. A missed goal says nothing about the grasp.
GRASP_FAILURES = ("dropped", "trigger not pressed", "not lifted")
#: How an attempt that turned the object for the next one begins its `failure` (not a
#: failure of the run: the instruction is done by the attempts after it).
REORIENTED = "reoriented"
#: Told each attempt's stages as they finish: ("motion", plan), ("simulate", judged outcome)
#: and ("attempt", `Attempt`) once it is judged.
Observer = Callable[[str, object], None]


@dataclass(frozen=True)
class Attempt:
    """One try: its number (from 1), the plan it executed (None when planning found none),
    the judged outcome of its physics, or the typed error that stopped its planning."""

    number: int
    plan: MotionPlan | None = None
    simulation: SimulationOutcome | None = None
    error: NlmanipError | None = None

    @property
    def failure(self) -> str | None:
        if self.error is not None:
            return f"{type(self.error).__name__}: {self.error.message}"
        return self.simulation.failure if self.simulation is not None else None

    @property
    def succeeded(self) -> bool:
        return self.simulation is not None and self.simulation.success

    def to_json(self) -> dict[str, Any]:
        return {
            "attempt": self.number,
            "failure": self.failure,
            "steps": len(self.plan.steps) if self.plan is not None else 0,
        }


@dataclass(frozen=True)
class Execution:
    """Every attempt in order and the run as judged: the first attempt's initial poses, the
    last one's final poses (`simulation`, None when no attempt reached physics); `error` is
    the last attempt's planning error, if it had one. Times are summed over attempts [s]."""

    attempts: tuple[Attempt, ...]
    simulation: SimulationOutcome | None
    error: NlmanipError | None
    timings_s: dict[str, float]

    @property
    def plan(self) -> MotionPlan | None:
        """Every phase that was executed, attempt after attempt."""
        plans = [a.plan for a in self.attempts if a.plan is not None]
        if len(plans) <= 1:
            return plans[0] if plans else None
        steps = tuple(s for p in plans for s in p.steps)
        planning = sum(p.planning_s for p in plans)
        details = {**plans[-1].details, "attempts": len(self.attempts)}
        return MotionPlan(steps, plans[-1].planner, planning, details)


def retried(failure: str | None) -> bool:
    """Whether a physics failure is one another try may mend: never one that knocked a
    bystander over, even on the way to dropping the object."""
    return failure is not None and failure.startswith(RETRIED) and "knocked over" not in failure


def execute_with_recovery(
    pipe: Pipeline,
    scene: Scene,
    ground: GroundResult,
    tasks: tuple[TaskGoal, ...],
    seed: int = 0,
    attempts: int = DEFAULT_ATTEMPTS,
    start: RobotState | None = None,
    viewer: Viewpoint | None = None,
    tell: Observer | None = None,
    first_plan: MotionPlan | None = None,
    planner: Pipeline | None = None,
) -> Execution:
    """Plan `tasks` in `scene` (or take `first_plan` for the first try), execute, judge; after
    a failure in `RETRIED` observe the settled world and plan again, up to `attempts` tries.
    `planner` plans (default `pipe`, which always simulates and judges); attempt k plans
    with seed `seed + k - 1`, so a retry in the same situation is not the same plan again."""
    if attempts < 1:
        raise ValueError(f"attempts must be at least 1, not {attempts}")
    say = tell or _nobody
    planning = planner or pipe
    timings = {"grasp": 0.0, "grasp_check": 0.0, "motion": 0.0, "simulate": 0.0}
    done: list[Attempt] = []
    judged: SimulationOutcome | None = None
    first_raw: SimulationOutcome | None = None
    state, now, goals = start, scene, tasks
    for number in range(1, attempts + 1):
        pipe.attempt = number
        if planning is not pipe:
            planning.attempt = number
        world = pipe.world(now)
        try:
            if number > 1:
                goals = _goals_again(pipe, ground, now, tasks, seed + number - 1, viewer)
            plan = first_plan if number == 1 and first_plan is not None else None
            turn = None
            if plan is None:
                request = MotionRequest(
                    now,
                    goals,
                    state.arm_q_rad if state else tuple(float(v) for v in world.arm_q()),
                    dict(planning.settings.components),
                    seed + number - 1,
                    in_hand=state.in_hand if state else None,
                    avoid=_failed_grasps(done, goals),
                )
                t = time.perf_counter()
                if number < attempts and _missed_trigger(done, request):
                    turn = _regrasp(planning, now, goals, request)
                    plan = turn.plan if turn is not None else None
                try:
                    plan = plan or planning.plan_motion(request)
                except NoGraspFound as exc:
                    # out of reach where it stands: turn it this attempt, use it the next
                    if number == attempts or not may_turn(exc, goals, request.in_hand):
                        raise
                    turn = plan_turn(
                        planning,
                        now,
                        goals,
                        request.start_q,
                        request.seed,
                        request.in_hand,
                        avoid=request.avoid,
                    )
                    plan = turn.plan
                _add_planning(timings, plan, time.perf_counter() - t)
            say("motion", plan)
            plan, raw = _simulate(
                pipe, planning, world, now, goals, plan, state, seed + number - 1,
                turn, say, timings,
            )  # fmt: skip
        except NlmanipError as exc:
            done.append(Attempt(number, error=exc))
            say("attempt", done[-1])
            return Execution(tuple(done), judged, exc, timings)
        finally:
            world.close()
        first_raw = first_raw or raw
        if turn is not None:
            judged = _turned(turn, raw, state.in_hand if state else None)
            done.append(Attempt(number, plan, judged))
            say("simulate", judged)
            say("attempt", done[-1])
            if not (judged.failure or "").startswith(REORIENTED) and not retried(judged.failure):
                break
            now, state = observe(now, raw)
            say("observe", now)
            continue
        whole = replace(
            raw,
            initial_poses=first_raw.initial_poses,
            forbidden_contacts=tuple(
                c for a in done if a.simulation for c in a.simulation.forbidden_contacts
            )
            + raw.forbidden_contacts,
        )
        judged = judge(pipe, scene, goals, whole, start, viewer)
        done.append(Attempt(number, plan, judged))
        say("simulate", judged)
        say("attempt", done[-1])
        if judged.success or not retried(judged.failure):
            break
        now, state = observe(now, raw)
        say("observe", now)
    return Execution(tuple(done), judged, None, timings)


def _simulate(
    pipe: Pipeline,
    planning: Pipeline,
    world: RobotWorld,
    scene: Scene,
    goals: tuple[TaskGoal, ...],
    plan: MotionPlan,
    state: RobotState | None,
    seed: int,
    turn: Turn | None,
    say: Observer,
    timings: dict[str, float],
) -> tuple[MotionPlan, SimulationOutcome]:
    """Run `plan` (`turn`'s, if it turns the object), its set-down planned again where the
    object sits off plan in the hand (`nlmanip.set_down`): the plan as run and what physics
    did. The physics' wall time and any planning in it go to their own `timings`."""
    start = time.perf_counter()
    replanning = [0.0]

    def planned_again(again: MotionPlan, seconds: float) -> None:
        _add_planning(timings, again, seconds)
        replanning[0] += seconds

    def physics(progress: PhysicsProgress) -> None:
        say("physics", progress)

    tasks = turn.tasks if turn is not None else goals
    if tasks:
        ran = simulate_looking(
            pipe, planning, world, scene, tasks, plan, state, seed, physics, planned_again,
            first_clause=turn is not None,
        )  # fmt: skip
    else:
        ran = plan, pipe.simulate(world, plan, state, physics)
    timings["simulate"] += time.perf_counter() - start - replanning[0]
    return ran


def _failed_grasps(done: list[Attempt], goals: tuple[TaskGoal, ...]) -> tuple[Grasp, ...]:
    """The grasps of the first task's object that attempts so far executed and physics
    failed with (`GRASP_FAILURES`): the next plan is to take it some other way."""
    if not goals:
        return ()
    active = goals[0].active
    failed: list[Grasp] = []
    for attempt in done:
        if attempt.plan is None or not (attempt.failure or "").startswith(GRASP_FAILURES):
            continue
        for step in attempt.plan.steps:
            if step.object_id == active and step.grasp is not None and step.grasp not in failed:
                failed.append(step.grasp)
    return tuple(failed)


def _missed_trigger(done: list[Attempt], request: MotionRequest) -> bool:
    """The last attempt's trigger finger did not press, and the device is still in the hand:
    pressing again with the same grasp misses the same way (the device has settled off the
    planned contacts), so it is set down and taken afresh instead."""
    last = done[-1].simulation if done else None
    held = request.in_hand
    return (
        last is not None
        and (last.failure or "").startswith("trigger not pressed")
        and held is not None
        and bool(request.tasks)
        and held.object_id == request.tasks[0].active
    )


def _regrasp(
    planning: Pipeline, scene: Scene, goals: tuple[TaskGoal, ...], request: MotionRequest
) -> Turn | None:
    """Set the held device down turned (`plan_turn`, a use with none of the request's
    `avoid` grasps to follow), so the next attempt takes it with a grasp of its own from
    where it settles; None when no turn can be planned (the attempt then presses again as
    held). Set down unturned where it stood, it tipped over or stayed in the hand more often
    than not (the sweep's spray, 3 of 4): its use grasp is no grasp to let go from in place."""
    try:
        turn = plan_turn(
            planning,
            scene,
            goals,
            request.start_q,
            request.seed,
            request.in_hand,
            avoid=request.avoid,
        )
    except NoGraspFound:
        return None
    return replace(turn, why="to take it afresh, its trigger having been missed in the hand")


def _turned(turn: Turn, raw: SimulationOutcome, in_hand: InHand | None) -> SimulationOutcome:
    """A reorientation's outcome as its attempt reports it: never a success (the instruction
    is still to do), failing with why the turn went wrong, or saying it was done."""
    why = turn_failure(turn, raw, in_hand)
    done = f"{REORIENTED}: {turn.describe()}, {turn.why}"
    return replace(raw, success=False, failure=why or done)


def _goals_again(
    pipe: Pipeline,
    ground: GroundResult,
    scene: Scene,
    tasks: tuple[TaskGoal, ...],
    seed: int,
    viewer: Viewpoint | None,
) -> tuple[TaskGoal, ...]:
    """The same objects and relations, their goals sampled again where things stand now."""
    again = pipe.resample_goals(ground, scene, seed, viewer)
    return tuple(replace(task, goals=goals) for task, goals in zip(tasks, again.goals, strict=True))


def _add_planning(timings: dict[str, float], plan: MotionPlan, planning_s: float) -> None:
    """The planner's wall time split: grasp synthesis, grasps tried in physics, the rest."""
    grasp_s = float(plan.details.get("grasp_s", 0.0))
    check_s = float(plan.details.get("grasp_check_s", 0.0))
    timings["grasp"] += grasp_s
    timings["grasp_check"] += check_s
    timings["motion"] += max(0.0, planning_s - grasp_s - check_s)


def _nobody(stage: str, output: object) -> None:
    """The observer when nobody watches."""
