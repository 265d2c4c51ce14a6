"""Planning one clause phase by phase: grasp choice, then approach, grasp, lift, and the rest.

`PhasePlanner` holds the robot world used for collision checks and IK and a `GraspSource`
(how grasps are proposed: from the capability map's approach directions, ICR per direction —
the integrated planner — or from a precomputed database — the decoupled baseline). Each
clause becomes `MotionStep`s; the world is then updated to where the clause leaves things
(the held object and the arm), so the next clause starts there. `arm_motions` plans the
motions themselves: straight hand lines and RRT paths; `letting_go` the release and the
hand's way back.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator

import numpy as np
from numpy.typing import NDArray

from nlmanip.errors import NoGraspFound, NotExecutable, PlanningFailed
from nlmanip.geometry import Pose, quaternion_from_yaw, rotation_matrix
from nlmanip.stages.grasp import Grasp
from nlmanip.stages.motion import MotionStep, TaskGoal
from nlmanip.stages.simulate import HandQ, Held, InHand, RobotWorld
from nlmanip.stages.spatial import GoalPose, named_references
from nlmanip_motion_ompl.arm_motions import ArmAt, ArmMotions, step
from nlmanip_motion_ompl.hand_paths import shift, shift_local
from nlmanip_motion_ompl.letting_go import LettingGo

Array = NDArray[np.float64]
#: The hand waits this far back along its approach before the final straight move [m].
PRE_GRASP_M = 0.08
LIFT_M = 0.12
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
#: A grasp can turn its object where it stands only with its approach this steep (cosine of
#: the angle to straight down).
FROM_ABOVE_COS = 0.7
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
PRESS_S = 0.8
#: A carried object keeps this far from everything on its way: held by friction, it swings
#: and lags behind the hand, and a path that only grazes a bystander pushes it over [m].
CARRY_CLEARANCE_M = 0.01
#: ... and tilts no further from upright than this on the way (or than it already is, held):
#: a joint path between two upright poses may roll the hand about its axis, and a drill
#: pivoting in a friction grasp went from 2° to 33° on such a path and fell out [rad].
CARRY_TILT_RAD = math.radians(15)
YAWS_RAD = tuple(math.radians(a) for a in (0, 45, -45, 90, -90, 135, -135, 180))


#: Grasps of (object id, its pose, "pick" or "use", arm joints, level approaches only).
GraspSource = Callable[[str, Pose, str, Array, bool], Iterator[Grasp]]


class PhasePlanner:
    """Plans clauses in `world` from a start configuration (see module docstring)."""

    def __init__(
        self,
        world: RobotWorld,
        grasps: GraspSource,
        open_hand: HandQ,
        let_go: Callable[[HandQ], HandQ],
        seed: int,
        budget_s: float,
        points: Callable[[str], Array],
        e_centroid: Callable[[str], Array | None],
    ) -> None:
        self.world = world
        self.grasps = grasps
        self.open_hand = open_hand
        self.motions = ArmMotions(world, seed, budget_s)
        # `let_go`: the hand opened from a grasp to let go of it (`HandModel.let_go`)
        self.letting_go = LettingGo(self.motions, open_hand, let_go)
        # an object's cloud in the world now (N, 3) [m]: its top, how far it reaches
        self.points = points
        self.e_centroid = e_centroid
        # what a clause left in the hand ("take the spray and put it on the tray"): the next
        # clause on the same object goes on from there instead of letting go to grasp it again
        self.holding: tuple[str, Grasp, Held, ArmAt] | None = None

    @property
    def queries(self) -> int:
        """RRT queries planned so far (straight joint paths need none)."""
        return self.motions.queries

    def start_holding(self, in_hand: InHand, q: Array) -> None:
        """The hand already holds `in_hand` at arm joints `q` (a run that goes on from the
        last one): the first clause on that object starts from there."""
        at = ArmAt(np.asarray(q, float), self.world.hand_pose(np.asarray(q, float)))
        self.holding = (in_hand.object_id, in_hand.grasp, in_hand.held, at)

    # --- one clause ------------------------------------------------------------------------

    def clause(self, index: int, task: TaskGoal, start_q: Array) -> tuple[list[MotionStep], Array]:
        """The steps of one clause and the arm's joints at its end."""
        kind = {"pick_and_place": "pick", "tool_use": "use", "device_use": "use"}[task.category]
        steps: list[MotionStep] = []
        holding = self.holding
        self.holding = None
        # any grasp can put an object down, but using it needs the grasp made for the use
        if holding is not None and holding[0] == task.active and kind in ("pick", holding[1].task):
            _, grasp, held, at = holding
        else:
            if holding is not None:
                # letting go in mid-air to grasp again would drop it
                what = f"{task.active} to {kind} it" if task.active == holding[0] else task.active
                raise NotExecutable(
                    f"the hand still holds {holding[0]} (grasped to {holding[1].task} it): "
                    f"put it down first, e.g. 'put it on the table', before acting on {what}"
                )
            pose = self.world.object_pose(task.active)
            fits = _sideways if _beneath(task) else _from_above if task.keep_yaw else None
            steps, grasp, at = self._reach_and_grasp(index, task, kind, pose, start_q, fits)
            held = Held(task.active, grasp.hand_pose_object.inverse())
        if task.category == "pick_and_place" and task.relation == "above":
            # "hold it above the plate": brought there and kept in the hand, not let go
            placed, at = self._place(index, task, grasp, held, at, let_go=False)
            steps += placed
            self.holding = (task.active, grasp, held, at)
        elif task.category == "pick_and_place" and task.relation is not None:
            steps += self._place(index, task, grasp, held, at)[0]
        elif task.category == "tool_use" and task.passive is not None:
            steps += self._apply_tool(index, task, grasp, held, at)
        else:  # nothing put down: the next clause may go on with it in hand
            if task.category == "device_use":
                press = np.array([at.q])
                steps.append(step("press", press, "press", index, task.active, grasp, at, PRESS_S))
            self.holding = (task.active, grasp, held, at)
        if not steps:  # nothing left to do with what is already held
            steps.append(step("hold", np.array([at.q]), "hold", index, task.active, grasp, at))
        last = steps[-1].trajectory.waypoints_rad[-1]
        return steps, np.asarray(last)

    # --- grasping ----------------------------------------------------------------------------

    def _reach_and_grasp(
        self,
        index: int,
        task: TaskGoal,
        kind: str,
        pose: Pose,
        start_q: Array,
        fits: Callable[[Pose], bool] | None = None,
    ) -> tuple[list[MotionStep], Grasp, ArmAt]:
        """Approach, grasp and lift with the first grasp that can be reached and lifted
        (and, given `fits`, whose hand pose in the world `fits` what the clause does next):
        straight up from a grasp beside a bystander, the fingers may hit it."""
        reasons: list[str] = []
        for grasp in self.grasps(task.active, pose, kind, start_q, fits is _sideways):
            hand = pose.compose(grasp.hand_pose_object)
            if fits is not None and not fits(hand):
                reasons.append(
                    "held from the side, it cannot be turned where it stands"
                    if task.keep_yaw
                    else "held from above, it cannot go in under anything"
                )
                continue
            pre = shift_local(hand, (0, 0, -PRE_GRASP_M))
            q_pre = self.world.inverse(pre, start_q)
            if q_pre is None:
                reasons.append("no IK for the pre-grasp pose")
                continue
            for shape, ignore in self._shapes(grasp, task.active):
                free = self.motions.validity(shape)
                if not free(q_pre):
                    reasons.append("the pre-grasp pose collides")
                    continue
                try:
                    approach = self.motions.line(ArmAt(q_pre, pre), hand, shape, None, ignore)
                except NotExecutable as exc:
                    reasons.append(str(exc))
                    continue
                path = self.motions.path(start_q, q_pre, free)
                if path is None:
                    reasons.append("no collision-free path to the pre-grasp pose")
                    continue
                # after the path: checking the lift moves the object in the planning world
                held = Held(task.active, grasp.hand_pose_object.inverse())
                up = shift(approach.end.hand, (0, 0, LIFT_M))
                lift = self.motions.try_line(approach.end, up, grasp.joints, held, (), skip=2)
                if lift is None:
                    self.world.place_object(task.active, pose)  # back where it stands
                    reasons.append("the lift collides or has no IK")
                    continue
                at_pre = ArmAt(q_pre, pre)
                x = task.active
                steps = [
                    step("approach", path, "open", index, x, None, at_pre, hand_q=shape),
                    step("grasp", approach.path, "close", index, x, grasp, approach.end),
                    step("lift", lift.path, "hold", index, x, grasp, lift.end),
                ]
                return steps, grasp, lift.end
        why = "; ".join(sorted(set(reasons))) or "no grasp proposed"
        raise NoGraspFound(f"no reachable {kind} grasp of {task.active}: {why}")

    def _shapes(self, grasp: Grasp, active: str) -> Iterator[tuple[HandQ, tuple[str, ...]]]:
        """Finger shapes to approach in, and what the approach may pass through: the open hand
        (its fingers end round the object, so the object itself is not checked), then the
        grasp's pre-shape, each fingertip waiting just out from its contact. An open hand
        reaching down to a knife lying flat puts its fingertips into the table; pre-shaped,
        it gets down there, and must then clear the object too."""
        yield self.open_hand, (active,)
        if grasp.approach_joints:
            yield grasp.approach_joints, ()

    # --- placing, tools ------------------------------------------------------------------------

    def _place(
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
        if _beneath(task) and not _sideways(at.hand):
            # turning it about the vertical at the goal keeps the hand as steep as it is now
            what, where = task.active.rsplit("_", 1)[0], (task.passive or "").rsplit("_", 1)[0]
            raise NotExecutable(
                f"cannot put {task.active} {(task.relation or '').replace('_', ' ')} "
                f"{task.passive}: it is held from above, and only a hand holding it from the "
                f"side fits in under there; put it down, then say it in one go, e.g. 'put the "
                f"{what} under the {where}'"
            )
        reasons: list[str] = []
        drop = UNDER_DROP_M if _beneath(task) else DROP_M
        for goal, hand, out, above, q_above in self._set_downs(
            task, held, at, carry, drop, reasons
        ):
            try:
                down = self.motions.line(ArmAt(q_above, above), hand, grasp.joints, held, ())
            except NotExecutable as exc:
                reasons.append(str(exc))
                continue
            if not self._stands_clear(task, hand, held, grasp, down.end.q, drop):
                reasons.append(
                    f"it would stand within {SET_DOWN_CLEARANCE_M * 100:.0f} cm of another object"
                )
                continue
            way_out = (out[0], out[1], 0.0) if _beneath(task) else None
            retreat = (
                self.letting_go.retreat(task.active, down.end, grasp, way_out) if let_go else None
            )
            if let_go and retreat is None:
                # the open hand would stay round the object, and it counts as never let go
                reasons.append(
                    "the hand, opened to let go there, cannot draw back up or the way it came"
                )
                continue
            path = self.motions.path(at.q, q_above, carry, carrying=True)
            if path is None:
                reasons.append("no collision-free transport path")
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
            return self._place(index, task, grasp, held, at, let_go, tilting=True)
        why = "; ".join(sorted(set(reasons))) or "the semantic field gave no goal"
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
        reasons: list[str],
    ) -> Iterator[tuple[GoalPose, Pose, tuple[float, float, float], Pose, Array]]:
        """Per goal of the field, best first, the hand poses (world) that set the object
        down there at each yaw it may stand at, with the hand's way in relative to it, the
        pose it waits at there and the arm's joints at that pose, the turns that move the
        arm least first (the largest joint change): an upright object may stand at any yaw,
        and the first one the arm reached could swing the held object round in its friction
        grip where another was a short move (on bench seed 0's 'put' layouts the transports'
        58.9 s became 49.9 s)."""
        for goal in task.goals[:GOALS_TRIED]:
            found: list[tuple[float, int, Pose, tuple[float, float, float], Pose, Array]] = []
            for yaw in YAWS_RAD[:1] if task.keep_yaw else YAWS_RAD:
                target = shift(goal.pose, (0, 0, drop_m)).compose(
                    Pose((0.0, 0.0, 0.0), quaternion_from_yaw(yaw))
                )
                # where the object really sits in the hand (it may have slipped since)
                hand = target.compose(held.object_in_hand.inverse())
                out = self._way_out(task, hand, held) if _beneath(task) else (0.0, 0.0, PRE_PLACE_M)
                above = shift(hand, out)
                q_above = self.world.inverse(above, at.q)
                if q_above is None or not carry(q_above):
                    where = "in front of the way in" if _beneath(task) else "above the goal"
                    reasons.append(f"no collision-free IK {where}")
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

    def _apply_tool(
        self,
        index: int,
        task: TaskGoal,
        grasp: Grasp,
        held: Held,
        at: ArmAt,
        tilting: bool = False,
    ) -> list[MotionStep]:
        """Bring the tool's E area just above the passive object's top, and hold it there;
        carried upright where it can be, as `_place` does."""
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
        reasons = []
        for dx, dy in [(0, 0), (0.03, 0), (-0.03, 0), (0, 0.03), (0, -0.03)]:
            delta = target + np.array([dx, dy, 0.0]) - e_world
            hand = shift(at.hand, tuple(delta))
            above = shift(hand, (0, 0, PRE_PLACE_M))
            q_above = self.world.inverse(above, at.q)
            if q_above is None or not carry(q_above):
                reasons.append("no collision-free IK above the target")
                continue
            try:
                down = self.motions.line(
                    ArmAt(q_above, above), hand, grasp.joints, held, (task.passive,)
                )
            except NotExecutable as exc:
                reasons.append(str(exc))
                continue
            path = self.motions.path(at.q, q_above, carry, carrying=True)
            if path is None:
                reasons.append("no collision-free path to the target")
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
            return self._apply_tool(index, task, grasp, held, at, tilting=True)
        raise NotExecutable(
            f"cannot bring {task.active}'s working end to {task.passive}: "
            + "; ".join(sorted(set(reasons)))
        )


def _tilt_rad(pose: Pose) -> float:
    """How far the pose's z axis is from the world's vertical [rad]."""
    return float(np.arccos(np.clip(rotation_matrix(pose.orientation)[2, 2], -1.0, 1.0)))


def _beneath(task: TaskGoal) -> bool:
    return task.category == "pick_and_place" and task.relation in ("below", "under")


def _sideways(hand: Pose) -> bool:
    """Whether a hand pose (world) approaches level enough to take its object in under
    something."""
    return abs(float(rotation_matrix(hand.orientation)[2, 2])) <= SIDEWAYS_SIN


def _from_above(hand: Pose) -> bool:
    """Whether a hand pose (world) comes down steeply enough to turn its object about the
    vertical where it stands: the wrist turns, where a hand beside the object would have to
    go round it."""
    return float(rotation_matrix(hand.orientation)[2, 2]) <= -FROM_ABOVE_COS


__all__ = ["PhasePlanner", "PlanningFailed"]
