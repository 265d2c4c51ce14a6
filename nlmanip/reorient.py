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

import numpy as np

from nlmanip.errors import NlmanipError, NoGraspFound, NotExecutable
from nlmanip.geometry import Pose, quaternion_from_yaw
from nlmanip.grounding.goals import clear_of_others
from nlmanip.grounding.resolver import placement_of
from nlmanip.scene import Scene
from nlmanip.stages.grasp import Grasp
from nlmanip.stages.motion import MotionPlan, MotionRequest, MotionStep, TaskGoal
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
#: Where no turn serves near where it stood (a drill 77 cm out beside a bottle, or 41 cm
#: in with its trigger beyond the wrist's reach), it is carried to a free place in front
#: of the robot: spots this far from the base [m] ...
OPEN_RADII_M = (0.45, 0.55, 0.65)
#: ... at these bearings from straight ahead [deg], the nearest free ones to where it stood
#: first, `OPEN_SPOTS` of them per turn.
OPEN_BEARINGS_DEG = tuple(range(-60, 61, 10))
OPEN_SPOTS = 5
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
    #: where it was carried to (world xy [m]), or None: set down where it stood
    moved_to: tuple[float, float] | None = None
    #: the turn and the use it is for, as planned: its set-down is planned again from them
    #: where the object sits off plan in the hand (`nlmanip.set_down`)
    tasks: tuple[TaskGoal, ...] = ()

    def describe(self) -> str:
        if self.moved_to is not None:
            x, y = self.moved_to
            turned = f" and turned it by {self.turn_deg:+d}°" if self.turn_deg else ""
            return f"moved {self.object_id} to ({x:.2f}, {y:.2f}) m{turned}"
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
    # where it stood first, for every turn; only then carried elsewhere, unturned first
    tries = [(deg, False) for deg in turns_deg] + [(deg, True) for deg in (0, *turns_deg)]
    for deg, moving in tries:
        turned = Pose((0.0, 0.0, 0.0), quaternion_from_yaw(math.radians(deg))).compose(
            Pose((0.0, 0.0, 0.0), stood.orientation)
        )
        spots = open_spots(scene, use.active, stood, turned.yaw_rad) if moving else _spots(stood)
        if not spots:
            continue
        goals = tuple(GoalPose(Pose(p, turned.orientation), 1.0) for p in spots)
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
        moved_to = _placed_xy(steps) if moving else None
        return Turn(
            use.active, deg, replace(plan, steps=steps), moved_to=moved_to, tasks=(turn, use)
        )
    why = "; ".join(reasons)
    raise NoGraspFound(
        f"no {use.category.replace('_', ' ')} grasp of {use.active} can be reached where it "
        f"stands, nor after turning it by any of {', '.join(f'{d:+d}' for d in turns_deg)}°"
        f" there or carrying it to a free place in front of the robot ({why})"
    )


def _placed_xy(steps: tuple[MotionStep, ...]) -> tuple[float, float]:
    """Where the turn's place step sets the object down (world xy, mm-rounded) [m]."""
    placed = next(s.goal for s in steps if s.phase == "place" and s.goal is not None)
    x, y = Pose.from_json(placed["pose"]).position[:2]
    return round(float(x), 3), round(float(y), 3)


def open_spots(
    scene: Scene, object_id: str, stood: Pose, yaw_rad: float
) -> list[tuple[float, float, float]]:
    """Free places in front of the robot (`OPEN_RADII_M` × `OPEN_BEARINGS_DEG`, within the
    scene's reach and on its table) where `object_id`, turned to `yaw_rad`, keeps clear of
    every other object's footprint: the `OPEN_SPOTS` nearest where it stood."""
    placements = [placement_of(o) for o in scene]
    active = next(p for p in placements if p.object_id == object_id)
    candidates = np.array(
        [
            (r * math.cos(math.radians(b)), r * math.sin(math.radians(b)))
            for r in OPEN_RADII_M
            for b in OPEN_BEARINGS_DEG
            if scene.reach.min_m <= r <= scene.reach.max_m
        ]
    ).reshape(-1, 2)
    centre, half = np.asarray(scene.table.center[:2]), np.asarray(scene.table.size[:2]) / 2
    on_table = np.all(np.abs(candidates - centre) <= half - active.extent.half_size_xy, axis=1)
    clear = on_table & clear_of_others(active, candidates, yaw_rad, placements)
    free = candidates[clear]
    order = np.argsort(np.linalg.norm(free - np.asarray(stood.position[:2]), axis=1))
    z = float(stood.position[2])
    return [(float(free[i, 0]), float(free[i, 1]), z) for i in order[:OPEN_SPOTS]]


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
