"""Stage `motion`: grasp and arm motion planned together, phase by phase (paper §4.3).

A `MotionRequest` holds what to do — one `TaskGoal` per clause with its scene ids and ranked
goal poses — and the world it happens in; a `MotionPlanner` answers with a `MotionPlan`: the
phases in order (approach, grasp, lift, transport, place, release, retreat; or present and
press for a device, apply for a tool), each an arm trajectory and a hand command. Joint angles
are radians in the arm's joint order, times seconds from the phase's start, poses in the world
frame (robot base at the origin facing +x, table top at z = 0).
"""

from __future__ import annotations

import hashlib
from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from nlmanip.config import PlanningLimits
from nlmanip.geometry import Pose
from nlmanip.scene import Scene
from nlmanip.stages.grasp import Grasp
from nlmanip.stages.simulate import InHand
from nlmanip.stages.spatial import GoalPose

Array = NDArray[np.float64]
#: What the hand does during a phase.
HAND_COMMANDS = ("open", "hold", "close", "press", "release")


@dataclass(frozen=True)
class TaskGoal:
    """One clause to carry out: `category` (pick_and_place, tool_use, device_use), the action
    verb, the active object's id, the passive one's (or None), the relation and its ranked
    goal poses for the active object (world frame; empty for a pick only); `passive_2` is
    `between`'s second reference; `keep_yaw`: the goals' yaw is the point (a reorientation,
    `nlmanip.reorient`), so the planner must not turn the object about the vertical to reach
    them, as it otherwise may."""

    category: str
    action: str
    active: str
    passive: str | None = None
    relation: str | None = None
    goals: tuple[GoalPose, ...] = ()
    passive_2: str | None = None
    distance_m: float | None = None
    keep_yaw: bool = False


@dataclass(frozen=True)
class MotionRequest:
    """Everything a planner needs, picklable (it crosses into the planner's worker process):
    the scene as it stands, the tasks in order, the arm's start joints, the component names
    to build the hand, grasp planner and simulator from, the seed and the wall-time limits
    (None: `Pipeline.plan_motion` fills in the settings' `planning` limits). `in_hand` is an
    object the hand already holds at `start_q` (the scene has it at its pose in the hand): a
    first clause on it goes on from there, any other object waits until it is put down.
    `plugins` are (name, module) of plugins the caller was given as objects
    (`Pipeline(extra_plugins=…)`) whose components the worker needs: it imports them.
    `avoid` are grasps (object frame) that already failed in physics during this run — the
    trigger missed, the object dropped or not lifted: a planner offers none of them again
    (`same_grasp`), since the same contacts fail the same way."""

    scene: Scene
    tasks: tuple[TaskGoal, ...]
    start_q: tuple[float, ...]
    components: Mapping[str, str]
    seed: int = 0
    limits: PlanningLimits | None = None
    in_hand: InHand | None = None
    plugins: tuple[tuple[str, str], ...] = ()
    avoid: tuple[Grasp, ...] = ()


@dataclass(frozen=True)
class Trajectory:
    """Arm joint waypoints (N, n_joints) [rad] at `times_s` (N,) from the phase's start."""

    waypoints_rad: Array = field(repr=False)
    times_s: Array = field(repr=False)

    @property
    def duration_s(self) -> float:
        return float(self.times_s[-1]) if len(self.times_s) else 0.0

    def to_json(self) -> dict[str, Any]:
        return {
            "times_s": [round(float(t), 4) for t in self.times_s],
            "waypoints_rad": [[round(float(v), 5) for v in q] for q in self.waypoints_rad],
        }


@dataclass(frozen=True)
class MotionStep:
    """One phase: the arm's trajectory, then the hand command (`HAND_COMMANDS`) with its
    finger targets (for `open`, the shape the fingers take before the arm moves: fully open
    when None, else a pre-shape to approach in; for `release`, the shape they open to: fully
    open when None, else the pre-shape, where an open hand would reach into the table); the
    clause it belongs to; the grasp in force (object frame) and, for a placing or applying
    phase, the goal it heads for."""

    phase: str
    trajectory: Trajectory
    hand: str
    clause: int
    object_id: str | None = None
    grasp: Grasp | None = None
    hand_q: Mapping[str, tuple[float, ...]] | None = None
    goal: Mapping[str, Any] | None = None
    hand_pose_world: Pose | None = None


@dataclass(frozen=True)
class MotionPlan:
    """The phases in order, which planner made them and how long planning took [s]."""

    steps: tuple[MotionStep, ...]
    planner: str
    planning_s: float
    details: Mapping[str, Any] = field(default_factory=dict)

    @property
    def waypoints(self) -> int:
        return sum(len(s.trajectory.times_s) for s in self.steps)

    @property
    def duration_s(self) -> float:
        return sum(s.trajectory.duration_s for s in self.steps)

    def digest(self) -> str:
        """A hash of every bit that reaches the robot — each phase's joints, times, hand
        command, finger targets and grasp: equal plans, equal digests, down to the last bit
        (README, reproducibility)."""
        h = hashlib.sha256()
        for s in self.steps:
            h.update(f"{s.phase}|{s.hand}|{s.object_id}|".encode())
            h.update(np.ascontiguousarray(s.trajectory.waypoints_rad, float).tobytes())
            h.update(np.ascontiguousarray(s.trajectory.times_s, float).tobytes())
            h.update(repr(sorted((s.hand_q or {}).items())).encode())
            if s.grasp is not None:
                g = s.grasp
                h.update(repr((g.hand_pose_object, sorted(g.joints.items()))).encode())
        return h.hexdigest()[:16]


class MotionPlanner(ABC):
    """A motion-stage component: `plan(request)` → `MotionPlan`, or `NotExecutable`
    (`NoGraspFound`, `PlanningFailed`, no IK) saying which phase failed and why."""

    name = "motion"

    def __init__(self, context: object = None) -> None:
        self.context = context

    @abstractmethod
    def plan(self, request: MotionRequest) -> MotionPlan:
        """Plan every task of the request, in order, from `start_q`."""

    def warm_up(  # noqa: B027 - optional
        self, components: Mapping[str, str], scene: Scene | None = None
    ) -> None:
        """Start, without waiting for it, what the first plan for these components (in
        `scene`, if given) needs — a worker process, its caches, the scene's world: the
        pipeline calls this before parsing, so the two run side by side. Must return at once
        and never fail; a planner with nothing to warm ignores it."""

    def close(self) -> None:  # noqa: B027 - optional: most planners keep no worker
        """Stop any worker the planner keeps."""
