"""Carrying a held object to a goal and setting it down there, or bringing a tool's working
end to what it works on: the goal's set-down poses, the carry's constraints (upright, clear of
bystanders), the straight way down and, by `letting_go`, the release and the hand's way back.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from itertools import product

import numpy as np
from numpy.typing import NDArray

from nlmanip.errors import NotExecutable
from nlmanip.geometry import Pose, quaternion_from_yaw, rotation_matrix
from nlmanip.stages.grasp import Grasp
from nlmanip.stages.motion import MotionStep, TaskGoal
from nlmanip.stages.simulate import HandQ, Held, RobotWorld
from nlmanip.stages.spatial import GoalPose, named_references
from nlmanip_motion_ompl.arm_motions import ArmAt, ArmMotions, step
from nlmanip_motion_ompl.hand_paths import shift
from nlmanip_motion_ompl.letting_go import LettingGo
from nlmanip_motion_ompl.reasons import Reasons

Array = NDArray[np.float64]
#: Above the goal before setting down; the object is let go this high above it [m].
PRE_PLACE_M = 0.10
#: Put *under* something, the object goes in sideways and the hand draws back out the same way,
#: this far past the reference's edge [m].
UNDER_MARGIN_M = 0.03
#: ... level, and is let go this high: held level it sits tilted in the hand (12-15° measured
#: on the mug), and set down lower its edge meets the table first and it tips over.
UNDER_DROP_M = 0.025
#: A grasp can take an object in under something only with its approach this close to
#: horizontal (sine of the angle to the table plane): from above, the hand's back is in the way.
SIDEWAYS_SIN = 0.6
DROP_M = 0.008
#: A set-down pose keeps this far from every object beside it, not from what it stands on:
#: turned at its goal an object covers a footprint the goal's sampler never checked (a drill
#: turned 45° came down on the plate's rim and fell over) [m].
SET_DOWN_CLEARANCE_M = 0.01
#: Relations whose reference the object touches where it is set down: not a neighbour.
SUPPORTS = ("on", "inside_of", "below", "under")
#: Goal poses of the semantic field tried, best first.
GOALS_TRIED = 6
#: A tool's E area ends this far above the passive object's top [m].
TOOL_CLEARANCE_M = 0.03
#: A carried object keeps this far from everything on its way: held by friction, it swings
#: and lags behind the hand, and a path that only grazes a bystander pushes it over [m].
CARRY_CLEARANCE_M = 0.01
#: ... and tilts no further from upright than this on the way (or than it already is, held):
#: a joint path between two upright poses may roll the hand about its axis, and a drill
#: pivoting in a friction grasp went from 2° to 33° on such a path and fell out [rad].
CARRY_TILT_RAD = math.radians(15)
YAWS_RAD = tuple(math.radians(a) for a in (0, 45, -45, 90, -90, 135, -135, 180))
#: Where a tool's working end may be held over its target, off its centre (x, y) [m].
TOOL_OFFSETS_M = ((0.0, 0.0), (0.03, 0.0), (-0.03, 0.0), (0.0, 0.03), (0.0, -0.03))


class Placing:
    """Plans the carrying part of a clause in `world` with `motions`; `points(id)` is an
    object's cloud in the world now (N, 3) [m], `e_centroid(id)` a tool's E area's centre
    in its own frame (None without one)."""

    def __init__(
        self,
        world: RobotWorld,
        motions: ArmMotions,
        letting_go: LettingGo,
        points: Callable[[str], Array],
        e_centroid: Callable[[str], Array | None],
    ) -> None:
        self.world = world
        self.motions = motions
        self.letting_go = letting_go
        self.points = points
        self.e_centroid = e_centroid

    def place(
        self,
        index: int,
        task: TaskGoal,
        grasp: Grasp,
        held: Held,
        at: ArmAt,
        let_go: bool = True,
        tilting: bool = False,
    ) -> tuple[list[MotionStep], ArmAt]:
        """Carry the object to a goal of the field and set it down there (with `let_go`,
        release it and draw back); the steps and where they leave the arm. It is carried
        upright (`CARRY_TILT_RAD`) to any goal it can be; only where it can be to none is it
        carried as the arm can (`tilting`): a plan that tilts it may still hold, and physics
        judges it; no plan cannot."""
        carry = self.motions.validity(grasp.joints, held, clearance_m=CARRY_CLEARANCE_M)
        if not tilting:
            carry = self._upright(held, at, carry)
        if beneath(task) and not sideways(at.hand):
            # turning it about the vertical at the goal keeps the hand as steep as it is now
            what, where = task.active.rsplit("_", 1)[0], (task.passive or "").rsplit("_", 1)[0]
            raise NotExecutable(
                f"cannot put {task.active} {(task.relation or '').replace('_', ' ')} "
                f"{task.passive}: it is held from above, and only a hand holding it from the "
                f"side fits in under there; put it down, then say it in one go, e.g. 'put the "
                f"{what} under the {where}'"
            )
        reasons = Reasons()
        drop = UNDER_DROP_M if beneath(task) else DROP_M
        for goal, hand, out, above, q_above in self._set_downs(
            task, held, at, carry, drop, reasons, grasp.joints
        ):
            try:
                down = self.motions.line(ArmAt(q_above, above), hand, grasp.joints, held, ())
            except NotExecutable as exc:
                reasons.add_error(exc)
                continue
            if not self._stands_clear(task, hand, held, grasp, down.end.q, drop):
                reasons.add(
                    f"it would stand within {SET_DOWN_CLEARANCE_M * 100:.0f} cm of another object"
                )
                continue
            way_out = (out[0], out[1], 0.0) if beneath(task) else None
            retreat = (
                self.letting_go.retreat(task.active, down.end, grasp, way_out) if let_go else None
            )
            if let_go and retreat is None:
                # the open hand would stay round the object, and it counts as never let go
                reasons.add(
                    "the hand, opened to let go there, cannot draw back up or the way it came"
                )
                continue
            path = self.motions.path(at.q, q_above, carry, carrying=True)
            if path is None:
                reasons.add("no collision-free transport path")
                continue
            release_at = down.end
            goal_json: dict[str, object] = {
                "relation": task.relation,
                "reference": task.passive,
                "pose": goal.pose.to_json(),
            }
            if task.passive_2 is not None:
                goal_json["reference_2"] = task.passive_2
            x = task.active
            steps = [
                step("transport", path, "hold", index, x, grasp, ArmAt(q_above, above)),
                step("place", down.path, "hold", index, x, grasp, release_at, goal=goal_json),
            ]
            if not let_go:
                return steps, release_at
            assert retreat is not None
            line, opened = retreat
            steps.append(
                step(
                    "release", down.path[-1:], "release", index, x, grasp, release_at,
                    hand_q=opened,
                )
            )  # fmt: skip
            steps.append(
                step("retreat", line.path, "open", index, None, None, line.end, hand_q=opened)
            )
            return steps, line.end
        if not tilting:
            return self.place(index, task, grasp, held, at, let_go, tilting=True)
        why = reasons.text("the semantic field gave no goal")
        tried = min(len(task.goals), GOALS_TRIED)
        if task.passive is None:  # a reorientation: set down turned where it stood
            raise NotExecutable(
                f"cannot set {task.active} down {task.relation} where it stands: {why} "
                f"({tried} goal poses tried)"
            )
        refs = named_references(task.passive, task.passive_2)
        raise NotExecutable(
            f"cannot place {task.active} {(task.relation or '').replace('_', ' ')} "
            f"{refs}: {why} ({tried} goal poses tried)"
        )

    def _set_downs(
        self,
        task: TaskGoal,
        held: Held,
        at: ArmAt,
        carry: Callable[[Array], bool],
        drop_m: float,
        reasons: Reasons,
        hand_q: HandQ | None = None,
    ) -> Iterator[tuple[GoalPose, Pose, tuple[float, float, float], Pose, Array]]:
        """Per goal of the field, best first, the hand poses (world) that set the object
        down there at each yaw it may stand at, with the hand's way in relative to it, the
        pose it waits at there and the arm's joints at that pose, the turns that move the
        arm least first (the largest joint change): an upright object may stand at any yaw,
        and the first one the arm reached could swing the held object round in its friction
        grip where another was a short move (on bench seed 0's 'put' layouts the transports'
        58.9 s became 49.9 s). Given `hand_q`, the fingers' shape, a pose above the goal
        that collides says with what."""
        for goal in task.goals[:GOALS_TRIED]:
            found: list[tuple[float, int, Pose, tuple[float, float, float], Pose, Array]] = []
            for yaw in YAWS_RAD[:1] if task.keep_yaw else YAWS_RAD:
                target = shift(goal.pose, (0, 0, drop_m)).compose(
                    Pose((0.0, 0.0, 0.0), quaternion_from_yaw(yaw))
                )
                # where the object really sits in the hand (it may have slipped since)
                hand = target.compose(held.object_in_hand.inverse())
                out = self._way_out(task, hand, held) if beneath(task) else (0.0, 0.0, PRE_PLACE_M)
                above = shift(hand, out)
                q_above = self.world.inverse(above, at.q)
                if q_above is None or not carry(q_above):
                    where = "in front of the way in" if beneath(task) else "above the goal"
                    hit = (
                        self.world.in_the_way(q_above, hand_q, held)
                        if q_above is not None and hand_q is not None
                        else ()
                    )
                    reasons.add(f"no collision-free IK {where}", hit)
                    continue
                moved = float(np.max(np.abs(q_above - at.q)))
                found.append((moved, len(found), hand, out, above, q_above))
            for _, _, hand, out, above, q_above in sorted(found, key=lambda f: f[:2]):
                yield goal, hand, out, above, q_above

    def _upright(
        self, held: Held, at: ArmAt, valid: Callable[[Array], bool]
    ) -> Callable[[Array], bool]:
        """`valid`, and the held object no more than `CARRY_TILT_RAD` from upright (or than
        it is at `at`, where it may already sit tilted in the hand)."""
        limit = max(CARRY_TILT_RAD, _tilt_rad(at.hand.compose(held.object_in_hand)))

        def upright_and_valid(q: Array) -> bool:
            object_pose = self.world.hand_pose(q).compose(held.object_in_hand)
            return _tilt_rad(object_pose) <= limit + 1e-6 and valid(q)

        return upright_and_valid

    def _stands_clear(
        self, task: TaskGoal, hand: Pose, held: Held, grasp: Grasp, q: Array, drop_m: float
    ) -> bool:
        """Whether the object let go from `hand` (`drop_m` above where it stands) keeps
        `SET_DOWN_CLEARANCE_M` from its neighbours. It is checked held just high enough that
        the surface it will stand on is out of that range, so only what is beside it counts;
        the reference it goes on, in or under is not a neighbour."""
        raise_m = max(0.0, SET_DOWN_CLEARANCE_M + 0.002 - drop_m)
        q_raised = self.world.inverse(shift(hand, (0, 0, raise_m)), q)
        if q_raised is None:
            return True  # the straight line down already passed: nothing to learn here
        supports = (task.passive,) if task.passive and task.relation in SUPPORTS else ()
        valid = self.motions.validity(grasp.joints, held, supports, SET_DOWN_CLEARANCE_M)
        return valid(q_raised)

    def _way_out(self, task: TaskGoal, hand: Pose, held: Held) -> tuple[float, float, float]:
        """Where the hand waits before taking the object in under the reference, relative to
        `hand`, its release pose: back along its approach, level, until the object, `held` as
        it is, is past the reference's farthest point that way (world) [m]."""
        assert task.passive is not None
        z_axis = rotation_matrix(hand.orientation)[:, 2]
        u = -z_axis[:2] / max(float(np.linalg.norm(z_axis[:2])), 1e-9)
        # the cloud in the object's own frame, wherever the collision checks last left it
        local = self.world.object_pose(task.active).inverse().apply(self.points(task.active))
        active = hand.compose(held.object_in_hand).apply(local)[:, :2]
        reference = self.points(task.passive)[:, :2]
        d = float(np.max(reference @ u) - np.min(active @ u)) + UNDER_MARGIN_M
        return (float(u[0] * d), float(u[1] * d), 0.0)

    def apply_tool(
        self,
        index: int,
        task: TaskGoal,
        grasp: Grasp,
        held: Held,
        at: ArmAt,
        tilting: bool = False,
    ) -> list[MotionStep]:
        """Bring the tool's E area just above the passive object's top, and hold it there;
        carried upright where it can be, as `place` does."""
        assert task.passive is not None
        carry = self.motions.validity(grasp.joints, held, (task.passive,), CARRY_CLEARANCE_M)
        if not tilting:
            carry = self._upright(held, at, carry)
        e_local = self.e_centroid(task.active)
        object_now = at.hand.compose(held.object_in_hand)
        e_world = (
            object_now.apply(e_local[None])[0]
            if e_local is not None
            else np.array(object_now.position)
        )
        passive = self.world.object_pose(task.passive)
        top = float(self.points(task.passive)[:, 2].max())
        target = np.array([passive.position[0], passive.position[1], top])
        target[2] += TOOL_CLEARANCE_M
        reasons = Reasons()
        # the hand as it holds the tool, turned about the vertical through the working end
        # where the arm cannot reach the target so: the spoon held from the side by its
        # handle's tip had no IK over the glass unturned, and the working end is what counts
        turns = [_turned_about(at.hand, e_world, yaw) for yaw in YAWS_RAD]
        for (dx, dy), turned in product(TOOL_OFFSETS_M, turns):
            delta = target + np.array([dx, dy, 0.0]) - e_world
            hand = shift(turned, tuple(delta))
            above = shift(hand, (0, 0, PRE_PLACE_M))
            q_above = self.world.inverse(above, at.q)
            if q_above is None or not carry(q_above):
                reasons.add("no collision-free IK above the target")
                continue
            try:
                down = self.motions.line(
                    ArmAt(q_above, above), hand, grasp.joints, held, (task.passive,)
                )
            except NotExecutable as exc:
                reasons.add_error(exc)
                continue
            path = self.motions.path(at.q, q_above, carry, carrying=True)
            if path is None:
                reasons.add("no collision-free path to the target")
                continue
            goal: dict[str, object] = {
                "relation": "at",
                "reference": task.passive,
                "pose": hand.to_json(),
            }
            x = task.active
            return [
                step("transport", path, "hold", index, x, grasp, ArmAt(q_above, above)),
                step("apply", down.path, "hold", index, x, grasp, down.end, goal=goal),
            ]
        if not tilting:
            return self.apply_tool(index, task, grasp, held, at, tilting=True)
        raise NotExecutable(
            f"cannot bring {task.active}'s working end to {task.passive}: "
            + reasons.text("no place tried")
        )


def _turned_about(hand: Pose, point: Array, yaw_rad: float) -> Pose:
    """`hand` turned by `yaw_rad` about the world's vertical through `point` (world)."""
    x, y, z = (float(v) for v in point)
    turn = Pose.from_yaw(x, y, z, yaw_rad).compose(Pose((-x, -y, -z)))
    return turn.compose(hand)


def _tilt_rad(pose: Pose) -> float:
    """How far the pose's z axis is from the world's vertical [rad]."""
    return float(np.arccos(np.clip(rotation_matrix(pose.orientation)[2, 2], -1.0, 1.0)))


def beneath(task: TaskGoal) -> bool:
    return task.category == "pick_and_place" and task.relation in ("below", "under")


def sideways(hand: Pose) -> bool:
    """Whether a hand pose (world) approaches level enough to take its object in under
    something."""
    return abs(float(rotation_matrix(hand.orientation)[2, 2])) <= SIDEWAYS_SIN
