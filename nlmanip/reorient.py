"""Reorienting an object whose use grasp the arm cannot reach where it stands.

A drill with its trigger towards the robot can be used only by a hand coming from beyond it,
which the arm cannot be. The robot then does what a person would: picks it up with any grasp
that lifts it, sets it down where it stood turned about the vertical, lets go — and plans the
use again from where physics left it (the settled poses are its perception: it observes, and
never assumes the pose the turn planned).

Which turn: each of `TURNS_DEG` in order is planned together with the use that would follow
it, in one motion request (the turn, then the use from where the turn plans to leave the
object), so a turn is executed only when its use can be planned. Only the turn's own phases
run; the use is planned again afterwards, from the observed world. The same serves any task
whose grasp is out of reach in place: a tool to apply, a device to press.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

from nlmanip.errors import NlmanipError, NoGraspFound, NotExecutable
from nlmanip.geometry import Pose, quaternion_from_yaw
from nlmanip.scene import Scene
from nlmanip.stages.grasp import Grasp
from nlmanip.stages.motion import MotionPlan, MotionRequest, TaskGoal
from nlmanip.stages.outcome import set_down_turned
from nlmanip.stages.simulate import InHand, SimulationOutcome
from nlmanip.stages.spatial import GoalPose

if TYPE_CHECKING:
    from nlmanip.pipeline import Pipeline

#: Turns about the vertical tried, in order [deg]: the half turn first (a trigger facing the
#: robot), then the quarter turns either way, then the rest of the 30° steps.
TURNS_DEG = (180, 90, -90, 120, -120, 60, -60)
#: Where it is set down, turned: where it stood, else this far from there towards the robot,
#: to either side or away (world xy) [m] — a half turn in place may be beyond the wrist.
SHIFTS_M = 0.06
#: The categories whose grasp is made for the use, not for carrying: a pick grasp of the same
#: object can be reached from far more directions, so turning the object mends them.
USES = ("device_use", "tool_use")
#: What a turn's pick-and-place says it does (its clause's action and its goal's relation).
TURN = "turned"


@dataclass(frozen=True)
class Turn:
    """A planned reorientation: `object_id` turned by `turn_deg` about the vertical where it
    stands; `plan` holds only the turn's own phases (pick, carry, set down, let go)."""

    object_id: str
    turn_deg: int
    plan: MotionPlan
    #: why it is turned, as the attempt reports it
    why: str = "no use grasp being reachable where it stood"

    def describe(self) -> str:
        if self.turn_deg == 0:
            return f"set {self.object_id} down where it stood"
        return f"turned {self.object_id} by {self.turn_deg:+d}° where it stands"


def may_turn(error: NlmanipError, tasks: tuple[TaskGoal, ...], in_hand: InHand | None) -> bool:
    """Whether a planning error is one a reorientation may mend: no reachable grasp for the
    first task, a use, of an object not already in the hand."""
    return (
        isinstance(error, NoGraspFound)
        and bool(tasks)
        and tasks[0].category in USES
        and (in_hand is None or in_hand.object_id != tasks[0].active)
    )


def plan_turn(
    planning: Pipeline,
    scene: Scene,
    tasks: tuple[TaskGoal, ...],
    start_q: tuple[float, ...],
    seed: int,
    in_hand: InHand | None = None,
    turns_deg: tuple[int, ...] = TURNS_DEG,
    avoid: tuple[Grasp, ...] = (),
) -> Turn:
    """The first of `turns_deg` after which the first task's use can be planned (with none of
    the grasps in `avoid`), with the turn's phases; `NoGraspFound` saying what the turns met
    when none can."""
    use = tasks[0]
    stood = standing_pose(scene, use.active, in_hand)
    reasons: dict[str, None] = {}  # each reason once, in the order met
    for deg in turns_deg:
        turned = Pose((0.0, 0.0, 0.0), quaternion_from_yaw(math.radians(deg))).compose(
            Pose((0.0, 0.0, 0.0), stood.orientation)
        )
        goals = tuple(GoalPose(Pose(p, turned.orientation), 1.0) for p in _spots(stood))
        turn = TaskGoal(
            "pick_and_place", TURN, use.active, relation=TURN, goals=goals, keep_yaw=True
        )
        components = dict(planning.settings.components)
        request = MotionRequest(
            scene, (turn, use), start_q, components, seed, in_hand=in_hand, avoid=avoid
        )
        try:
            plan = planning.plan_motion(request)
        except NotExecutable as exc:
            reasons[exc.message] = None
            continue
        steps = tuple(s for s in plan.steps if s.clause == 0)
        return Turn(use.active, deg, replace(plan, steps=steps))
    why = "; ".join(reasons)
    raise NoGraspFound(
        f"no {use.category.replace('_', ' ')} grasp of {use.active} can be reached where it "
        f"stands, nor after turning it by any of {', '.join(f'{d:+d}' for d in turns_deg)}°"
        f" ({why})"
    )


def standing_pose(scene: Scene, object_id: str, in_hand: InHand | None) -> Pose:
    """Where `object_id` stands to be turned: where the scene has it, or — held in the hand,
    tilted as it settled there — where it stood on the table before it was picked up."""
    if in_hand is not None and in_hand.object_id == object_id:
        return in_hand.picked_from
    return scene.get(object_id).pose


def _spots(pose: Pose) -> list[tuple[float, float, float]]:
    """Where the object stood, then `SHIFTS_M` towards the robot (its base at the world's
    origin), to its left, to its right and away."""
    x, y, z = pose.position
    norm = max(math.hypot(x, y), 1e-9)
    ux, uy = x / norm, y / norm
    d = SHIFTS_M
    offsets = [
        (0.0, 0.0),
        (-ux * d, -uy * d),
        (-uy * d, ux * d),
        (uy * d, -ux * d),
        (ux * d, uy * d),
    ]
    return [(x + dx, y + dy, z) for dx, dy in offsets]


def turn_failure(turn: Turn, raw: SimulationOutcome, in_hand: InHand | None = None) -> str | None:
    """None when physics left the turned object where a use can be planned, else why not
    (a forbidden contact first: a pick grasp must not touch A or E either); an object turned
    from the hand (`in_hand`) is judged upright against how it stood before it was picked."""
    if raw.forbidden_contacts:
        c = raw.forbidden_contacts[0]
        return (
            f"forbidden contact: {c['finger']} touched {c['label']} of {c['object']} "
            "while turning it"
        )
    dropped = raw.details.get("dropped_in", {}).get(turn.object_id)
    initial = dict(raw.initial_poses)
    if in_hand is not None and in_hand.object_id == turn.object_id:
        initial[turn.object_id] = in_hand.picked_from
    return set_down_turned(turn.object_id, initial, raw.final_poses, raw.held, dropped)
