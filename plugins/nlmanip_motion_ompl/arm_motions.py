"""The arm's motions a phase is made of: straight hand lines solved by IK, and collision-free
joint paths (straight when that is clear, else OMPL's RRTConnect), each time-parameterised
into a `MotionStep`. `PhasePlanner` decides which motions a clause needs; this plans them.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from nlmanip.errors import NotExecutable
from nlmanip.geometry import Pose
from nlmanip.stages.grasp import Grasp
from nlmanip.stages.motion import MotionStep, Trajectory
from nlmanip.stages.simulate import HandQ, Held, RobotWorld
from nlmanip_motion_ompl.hand_paths import interpolate
from nlmanip_motion_ompl.reasons import Blocked
from nlmanip_motion_ompl.rrt import plan_path, straight_is_valid
from nlmanip_motion_ompl.timing import parameterise

Array = NDArray[np.float64]
#: Hand travel between IK solutions along a straight line [m].
CARTESIAN_STEP_M = 0.01
#: A straight line whose next IK solution jumps further than this in any joint is not
#: straight for the arm (the solver flipped to another branch) [rad].
IK_JUMP_RAD = 0.5
#: Joint speed and acceleration limits with an object in hand: it is held by friction alone,
#: and the path's corners are taken at cruise speed, so a faster arm flings it out.
HELD_VELOCITY_RAD_S = 0.5
HELD_ACCELERATION_RAD_S2 = 1.0


@dataclass(frozen=True)
class ArmAt:
    """Where a motion leaves the arm: its joints [rad] and the hand pose (world)."""

    q: Array
    hand: Pose


@dataclass(frozen=True)
class Line:
    """A straight hand motion: joint waypoints (N, n_joints) [rad] and where it ends."""

    path: Array
    end: ArmAt


class ArmMotions:
    """Plans motions in `world` (used for IK and collision checks only). Each RRT query is
    seeded with `seed` plus the number of queries so far, so a plan repeats exactly."""

    def __init__(self, world: RobotWorld, seed: int, budget_s: float) -> None:
        self.world = world
        self.seed = seed
        self.budget_s = budget_s
        self.lower, self.upper = world.arm_limits()
        self.queries = 0

    def validity(
        self,
        hand_q: HandQ,
        held: Held | None = None,
        ignore: tuple[str, ...] = (),
        clearance_m: float = 0.0,
    ) -> Callable[[Array], bool]:
        """Whether arm joints q are collision-free with the fingers at `hand_q`, carrying
        `held`, passing through `ignore`, keeping `clearance_m` [m] from everything."""

        def valid(q: Array) -> bool:
            return self.world.is_valid(q, hand_q, held, ignore, clearance_m)

        return valid

    def path(
        self, start: Array, goal: Array, valid: Callable[[Array], bool], carrying: bool = False
    ) -> Array | None:
        """Joint waypoints from `start` to `goal` through valid configurations, or None;
        `carrying` an object, as short as OMPL's rope shortcut makes them (`plan_path`)."""
        if straight_is_valid(valid, start, goal):
            return np.array([start, goal])
        self.queries += 1
        seed = self.seed + self.queries
        return plan_path(valid, start, goal, self.lower, self.upper, seed, self.budget_s, carrying)

    def line(
        self,
        at: ArmAt,
        to: Pose,
        hand_q: HandQ,
        held: Held | None,
        ignore: tuple[str, ...],
        skip: int = 0,
        name_blockers: bool = True,
    ) -> Line:
        """A straight hand motion (position interpolated, orientation slerped) by IK; its
        first `skip` waypoints are not collision-checked (a lift starts touching the table).
        `NotExecutable` says why it cannot be done (`Blocked`, with `name_blockers`, naming
        what is in the way)."""
        distance = float(np.linalg.norm(np.subtract(to.position, at.hand.position)))
        steps = max(2, math.ceil(distance / CARTESIAN_STEP_M))
        valid = self.validity(hand_q, held, ignore)
        q = at.q
        path = [q]
        for k, t in enumerate(np.linspace(0, 1, steps + 1)[1:], start=1):
            pose = interpolate(at.hand, to, float(t))
            nxt = self.world.inverse(pose, q)
            if nxt is None or np.abs(nxt - q).max() > IK_JUMP_RAD:
                raise NotExecutable("no IK along the straight approach")
            if k > skip and not valid(nxt):
                hit = self.world.in_the_way(nxt, hand_q, held, ignore) if name_blockers else ()
                raise Blocked("the straight approach collides", hit)
            path.append(nxt)
            q = nxt
        return Line(np.array(path), ArmAt(q, to))

    def try_line(
        self,
        at: ArmAt,
        to: Pose,
        hand_q: HandQ,
        held: Held | None,
        ignore: tuple[str, ...],
        skip: int = 0,
    ) -> Line | None:
        """`line`, or None where it cannot be done (one of several ways to try)."""
        try:
            return self.line(at, to, hand_q, held, ignore, skip, name_blockers=False)
        except NotExecutable:
            return None


def step(
    phase: str,
    path: Array,
    hand: str,
    clause: int,
    object_id: str | None,
    grasp: Grasp | None,
    end: ArmAt,
    hold_s: float = 0.0,
    goal: dict[str, object] | None = None,
    hand_q: HandQ | None = None,
) -> MotionStep:
    """A phase's `MotionStep` from its joint waypoints: held objects travel slower, and a
    `hold_s` > 0 stands still that long while the hand works (a trigger press)."""
    if hand == "hold":
        trajectory = parameterise(
            path, HELD_VELOCITY_RAD_S, HELD_ACCELERATION_RAD_S2, stop_at_corners=True
        )
    else:
        trajectory = parameterise(path)
    if hold_s > 0:
        q = trajectory.waypoints_rad[-1]
        trajectory = Trajectory(np.array([q, q]), np.array([0.0, hold_s]))
    return MotionStep(
        phase=phase,
        trajectory=trajectory,
        hand=hand,
        clause=clause,
        object_id=object_id,
        grasp=grasp,
        hand_q=hand_q if hand_q is not None else grasp.joints if grasp is not None else None,
        goal=goal,
        hand_pose_world=end.hand,
    )
