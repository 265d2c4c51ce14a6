"""Planning one clause phase by phase: grasp choice, then approach, grasp, lift, and the rest.

`PhasePlanner` holds the robot world used for collision checks and IK and a `GraspSource`
(how grasps are proposed: from the capability map's approach directions, ICR per direction —
the integrated planner — or from a precomputed database — the decoupled baseline). Each
clause becomes `MotionStep`s; the world is then updated to where the clause leaves things
(the held object and the arm), so the next clause starts there. `arm_motions` plans the
motions themselves: straight hand lines and RRT paths; `placing` what a clause does with the
object once it is in the hand (set it down at a goal, bring a tool to its work), and
`letting_go` the release and the hand's way back.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator

import numpy as np
from numpy.typing import NDArray

from nlmanip.errors import NoGraspFound, NotExecutable, PlanningFailed
from nlmanip.geometry import Pose, rotation_matrix
from nlmanip.stages.grasp import Grasp
from nlmanip.stages.motion import MotionStep, TaskGoal
from nlmanip.stages.simulate import HandQ, Held, InHand, RobotWorld
from nlmanip_motion_ompl.arm_motions import ArmAt, ArmMotions, Line, step
from nlmanip_motion_ompl.hand_paths import shift, shift_local
from nlmanip_motion_ompl.letting_go import LettingGo
from nlmanip_motion_ompl.placing import Placing, beneath, sideways
from nlmanip_motion_ompl.reasons import Reasons

Array = NDArray[np.float64]
#: The hand waits this far back along its approach before the final straight move [m],
#: or, where it cannot wait there (a bystander in the way, no IK), this much closer: the
#: drill's firmest use grasp in the tabletop has the wrist in the spray at 8 cm, not at 5.
PRE_GRASP_M = 0.08
PRE_GRASP_CLOSER_M = 0.05
LIFT_M = 0.12
#: A grasp can turn its object where it stands only with its approach this steep (cosine of
#: the angle to straight down).
FROM_ABOVE_COS = 0.7
#: The empty hand reaching for a grasp keeps this far from every object where it can [m]:
#: planned to touch nothing, the arm under position control tracks its path 7-9 mrad
#: behind, and a glass the fingers brushed on their way past it fell over before it was
#: grasped.
REACH_CLEARANCE_M = 0.01
#: A device is pressed this long once grasped [s].
PRESS_S = 0.8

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
        letting_go = LettingGo(self.motions, open_hand, let_go)
        self.placing = Placing(world, self.motions, letting_go, points, e_centroid)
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
            fits = sideways if beneath(task) else _from_above if task.keep_yaw else None
            steps, grasp, at = self._reach_and_grasp(index, task, kind, pose, start_q, fits)
            held = Held(task.active, grasp.hand_pose_object.inverse())
        if task.category == "pick_and_place" and task.relation == "above":
            # "hold it above the plate": brought there and kept in the hand, not let go
            placed, at = self.placing.place(index, task, grasp, held, at, let_go=False)
            steps += placed
            self.holding = (task.active, grasp, held, at)
        elif task.category == "pick_and_place" and task.relation is not None:
            steps += self.placing.place(index, task, grasp, held, at)[0]
        elif task.category == "tool_use" and task.passive is not None:
            steps += self.placing.apply_tool(index, task, grasp, held, at)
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
        reasons = Reasons()
        for grasp in self.grasps(task.active, pose, kind, start_q, fits is sideways):
            hand = pose.compose(grasp.hand_pose_object)
            if fits is not None and not fits(hand):
                reasons.add(
                    "held from the side, it cannot be turned where it stands"
                    if task.keep_yaw
                    else "held from above, it cannot go in under anything"
                )
                continue
            for shape, free, at_pre, approach in self._approaches(grasp, hand, start_q, reasons):
                path = self._reach(start_q, at_pre.q, shape, free)
                if path is None:
                    reasons.add("no collision-free path to the pre-grasp pose")
                    continue
                # after the path: checking the lift moves the object in the planning world
                held = Held(task.active, grasp.hand_pose_object.inverse())
                up = shift(approach.end.hand, (0, 0, LIFT_M))
                lift = self.motions.try_line(approach.end, up, grasp.joints, held, (), skip=2)
                if lift is None:
                    self.world.place_object(task.active, pose)  # back where it stands
                    reasons.add("the lift collides or has no IK")
                    continue
                x = task.active
                steps = [
                    step("approach", path, "open", index, x, None, at_pre, hand_q=shape),
                    step("grasp", approach.path, "close", index, x, grasp, approach.end),
                    step("lift", lift.path, "hold", index, x, grasp, lift.end),
                ]
                return steps, grasp, lift.end
        why = reasons.text("no grasp proposed")
        raise NoGraspFound(f"no reachable {kind} grasp of {task.active}: {why}")

    def reachable(self, grasp: Grasp, pose: Pose, start_q: Array) -> bool:
        """Whether the hand can wait before `grasp` of an object at `pose` and move straight
        in to it, from near `start_q` (the first of `_reach_and_grasp`'s tests, no path
        planned): a grasp worth trying in physics."""
        hand = pose.compose(grasp.hand_pose_object)
        return next(self._approaches(grasp, hand, start_q, Reasons()), None) is not None

    def _approaches(
        self, grasp: Grasp, hand: Pose, start_q: Array, reasons: Reasons
    ) -> Iterator[tuple[HandQ, Callable[[Array], bool], ArmAt, Line]]:
        """For each finger shape (`_shapes`) whose pre-grasp pose is free: the shape, its
        validity test, the arm waiting at the pre-grasp pose, and the straight move in to
        `hand` from there; `reasons` says why not."""
        for back in (PRE_GRASP_M, PRE_GRASP_CLOSER_M):
            pre = shift_local(hand, (0, 0, -back))
            q_pre = self.world.inverse(pre, start_q)
            if q_pre is None:
                reasons.add("no IK for the pre-grasp pose")
                continue
            at_pre = ArmAt(q_pre, pre)
            for shape in self._shapes(grasp):
                free = self.motions.validity(shape)
                if not free(q_pre):
                    hit = self.world.in_the_way(q_pre, shape)
                    reasons.add("the pre-grasp pose collides", hit)
                    continue
                try:
                    approach = self.motions.line(at_pre, hand, shape, None, ())
                except NotExecutable as exc:
                    reasons.add_error(exc)
                    continue
                yield shape, free, at_pre, approach

    def _reach(
        self, start_q: Array, q_pre: Array, shape: HandQ, free: Callable[[Array], bool]
    ) -> Array | None:
        """A path to the pre-grasp pose keeping `REACH_CLEARANCE_M` from the objects, or,
        where the hand starts or waits closer to some (the grasped object or a bystander),
        from all the others, or else one merely free. On the paper's seed 19 the drill's
        5 cm wait was 2 mm into the spray's margin, and the unpadded path on to it brushed
        the bottle over."""
        padded = self.motions.validity(shape, clearance_m=REACH_CLEARANCE_M)
        if padded(start_q) and padded(q_pre):
            path = self.motions.path(start_q, q_pre, padded)
            if path is not None:
                return path
        else:
            close = tuple(
                sorted(
                    {
                        *self.world.near(start_q, shape, REACH_CLEARANCE_M),
                        *self.world.near(q_pre, shape, REACH_CLEARANCE_M),
                    }
                )
            )
            others = self.motions.validity(shape, ignore=close, clearance_m=REACH_CLEARANCE_M)

            def clear_of_others(q: Array) -> bool:
                return others(q) and free(q)

            if close and clear_of_others(start_q) and clear_of_others(q_pre):
                path = self.motions.path(start_q, q_pre, clear_of_others)
                if path is not None:
                    return path
        return self.motions.path(start_q, q_pre, free)

    def _shapes(self, grasp: Grasp) -> Iterator[HandQ]:
        """Finger shapes to approach in: the open hand, then the grasp's pre-shape, each
        fingertip waiting just out from its contact. Both must pass the object itself by:
        on the kitchen's blue mug, an open hand let down past the rim unchecked shoved the
        mug 3 cm and tipped it 13° before the fingers closed, and each finger then touched
        the rim (E). An open hand reaching down to a knife lying flat puts its fingertips
        into the table; pre-shaped, it gets down there."""
        yield self.open_hand
        if grasp.approach_joints:
            yield grasp.approach_joints


def _from_above(hand: Pose) -> bool:
    """Whether a hand pose (world) comes down steeply enough to turn its object about the
    vertical where it stands: the wrist turns, where a hand beside the object would have to
    go round it."""
    return float(rotation_matrix(hand.orientation)[2, 2]) <= -FROM_ABOVE_COS


__all__ = ["PhasePlanner", "PlanningFailed"]
