"""Setting an object down from where it really sits in the hand.

A friction grasp lets an object pivot or slide as it is lifted: a drill taken by its housing
hung 11° off upright in the hand, was set down as planned, landed on one edge and tipped
over. So a clause that carries its object somewhere runs in two parts. First the approach,
grasp and lift; then the robot looks at the object in its hand (the settled simulator state
is its perception, never the planned pose) and, where the plan would set it down more than
`OFF_M` from where it meant to or, an object that can tip over, tilted more than `OFF_DEG`,
the rest is planned again from there, the object held as it is. The second part runs on in
the same world, so nothing is reset.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np

from nlmanip.errors import NlmanipError
from nlmanip.geometry import rotation_matrix
from nlmanip.objectdb.catalog import ObjectEntry
from nlmanip.objectdb.extents import extent_of
from nlmanip.observation import observe
from nlmanip.stages.motion import MotionPlan, MotionRequest, MotionStep, TaskGoal
from nlmanip.stages.simulate import (
    InHand,
    ProgressReport,
    RobotState,
    RobotWorld,
    SimulationOutcome,
)

if TYPE_CHECKING:
    from nlmanip.pipeline import Pipeline
    from nlmanip.scene import Scene

#: A set-down the plan would miss by more than the planner's own clearance to neighbours
#: (1 cm) could land on one [m]; ...
OFF_M = 0.01
#: ... or, an object taller than its base is wide, tilted this far from how the plan holds
#: it, which moves the far edge of a 20 cm object as much: it lands on an edge first (the
#: drills that tipped over hung 11-12° off). A knife lying flat 5° off settles on its face,
#: and planned again for it the set-down's opening thumb flipped it [deg].
OFF_DEG = 3.0
#: Phases that set down or bring the held object to its goal.
GOAL_PHASES = ("place", "apply")


def split_after_lift(plan: MotionPlan) -> int | None:
    """How many of `plan`'s steps run before the first look at the object in the hand: up to
    the end of the first clause's lift, when that clause then carries the object to a goal;
    None when it does not (a pick, a use in place)."""
    steps = plan.steps
    lift = next((i for i, s in enumerate(steps) if s.phase == "lift" and s.clause == 0), None)
    if lift is None:
        return None
    end = lift + 1
    while end < len(steps) and steps[end].phase == "lift":
        end += 1
    carried = any(s.phase in GOAL_PHASES and s.clause == 0 for s in steps[end:])
    return end if carried else None


def off_plan(steps: tuple[MotionStep, ...], in_hand: InHand) -> tuple[float, float] | None:
    """How far [m] and how much tilted (its up axis) [deg] the object held as `in_hand` has
    it would be where the first goal phase of `steps` lets it go, from where that plan has
    it there; None when the steps set nothing down with this object."""
    step = next(
        (s for s in steps if s.phase in GOAL_PHASES and s.object_id == in_hand.object_id), None
    )
    if step is None or step.hand_pose_world is None or step.grasp is None:
        return None
    planned = step.hand_pose_world.compose(step.grasp.hand_pose_object.inverse())
    actual = step.hand_pose_world.compose(in_hand.object_in_hand)
    moved = float(np.linalg.norm(np.subtract(actual.position, planned.position)))
    up = rotation_matrix(planned.orientation)[:, 2] @ rotation_matrix(actual.orientation)[:, 2]
    return moved, math.degrees(math.acos(float(np.clip(up, -1.0, 1.0))))


def can_tip(entry: ObjectEntry) -> bool:
    """Whether the object, standing as its frame has it, is taller than its base is wide:
    its centre of mass (about half way up) above the base's nearest edge."""
    extent = extent_of(entry.require_cloud())
    half = (np.asarray(extent.aabb_max) - np.asarray(extent.aabb_min)) / 2
    return bool(half[2] > min(half[0], half[1]))


def simulate_looking(
    pipe: Pipeline,
    planning: Pipeline,
    world: RobotWorld,
    scene: Scene,
    tasks: tuple[TaskGoal, ...],
    plan: MotionPlan,
    start: RobotState | None,
    seed: int,
    progress: ProgressReport | None = None,
    planned: Callable[[MotionPlan, float], None] | None = None,
    first_clause: bool = False,
) -> tuple[MotionPlan, SimulationOutcome]:
    """Run `plan` in `world` (module docstring): the plan as run — its first part and the
    rest, planned again by `planning` where the object sits off plan — and what the physics
    did over both. `planned` hears of each plan made here, with its wall time [s];
    `first_clause`: `plan` holds the first of `tasks` only (a turn before its use), and so
    does the rest planned again."""
    split = split_after_lift(plan)
    if split is None:
        return plan, pipe.simulate(world, plan, start, progress)
    first = replace(plan, steps=plan.steps[:split])
    lifted = pipe.simulate(world, first, start, progress)
    end = lifted.robot_end
    if end is None or end.in_hand is None or lifted.held != end.in_hand.object_id:
        return first, lifted  # it fell: nothing left to set down
    rest = replace(plan, steps=plan.steps[split:])
    off = off_plan(rest.steps, end.in_hand)
    entry = scene.get(end.in_hand.object_id).entry
    again = None
    if off is not None and (off[0] > OFF_M or (off[1] > OFF_DEG and can_tip(entry))):
        again = _replanned(planning, scene, lifted, tasks, end, seed, planned)
        if again is not None and first_clause:
            again = replace(again, steps=tuple(s for s in again.steps if s.clause == 0))
    rest = again or rest
    carried = pipe.simulate(world, rest, end, progress)
    details = {**dict(plan.details), "set_down_replanned": again is not None}
    if off is not None:
        details["set_down_off_m"] = round(off[0], 4)
        details["set_down_off_deg"] = round(off[1], 2)
    ran = replace(plan, steps=first.steps + rest.steps, details=details)
    return ran, _joined(lifted, carried)


def _replanned(
    planning: Pipeline,
    scene: Scene,
    lifted: SimulationOutcome,
    tasks: tuple[TaskGoal, ...],
    end: RobotState,
    seed: int,
    planned: Callable[[MotionPlan, float], None] | None,
) -> MotionPlan | None:
    """The rest of `tasks` planned from where the lift left the robot and the object in its
    hand; None where no plan is found from there (the rest as first planned then runs)."""
    now, _ = observe(scene, lifted)
    request = MotionRequest(
        now,
        tasks,
        end.arm_q_rad,
        dict(planning.settings.components),
        seed,
        in_hand=end.in_hand,
    )
    try:
        plan = planning.plan_motion(request)
    except NlmanipError:
        return None
    if planned is not None:
        planned(plan, plan.planning_s)
    return plan


def _joined(first: SimulationOutcome, then: SimulationOutcome) -> SimulationOutcome:
    """One outcome of two runs in the same world, the second going on where the first ended."""
    dropped: Mapping[str, Any] = {
        **dict(first.details.get("dropped_in", {})),
        **dict(then.details.get("dropped_in", {})),
    }
    return replace(
        then,
        initial_poses=first.initial_poses,
        trigger_pressed=first.trigger_pressed or then.trigger_pressed,
        forbidden_contacts=first.forbidden_contacts
        + tuple(c for c in then.forbidden_contacts if c not in first.forbidden_contacts),
        simulated_s=first.simulated_s + then.simulated_s,
        details={**dict(then.details), "dropped_in": dict(dropped)},
    )
