"""Stage `simulate`: a robot world — collision checks and kinematics for planning, physics for
execution — and the outcome of running a plan (`CONTRACT.md`'s `simulation` object).

`Simulator` is the component (`plugins/nlmanip_sim_pybullet` is the built-in one); a
`RobotWorld` is one scene loaded with the arm and hand, owning its own physics client. Frames:
the world has the robot base at the origin facing +x and the table top at z = 0; a *hand pose*
is the hand frame (`nlmanip.stages.hand`) in the world. Arm configurations are joint angles
[rad] in the order of `arm_joint_names`; hand configurations map each finger to its actuated
joint values.
"""

from __future__ import annotations

import hashlib
from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from nlmanip.geometry import Pose
from nlmanip.scene import Scene
from nlmanip.stages.grasp import Grasp
from nlmanip.stages.hand import Hand

Array = NDArray[np.float64]
HandQ = Mapping[str, tuple[float, ...]]


@dataclass(frozen=True)
class Held:
    """An object carried in the hand: its id and its pose in the hand frame."""

    object_id: str
    object_in_hand: Pose


@dataclass(frozen=True)
class Inertial:
    """What a carried object weighs on the hand: its mass [kg], its centre of mass in its own
    frame [m], the friction coefficient of the hand's contacts on it, and the world's gravity
    (along world −z) [m/s²]."""

    mass_kg: float
    com_object: tuple[float, float, float]
    friction: float
    gravity_m_s2: float = 9.81


@dataclass(frozen=True)
class InHand:
    """An object the hand holds when a run ends, so the next run can start with it there.

    `grasp` is the grasp it was taken with; `object_in_hand` the object frame in the hand
    frame and `hand_q_rad` the fingers' actuated joints [rad], both as measured at the end
    (they include any slip); `finger_targets_rad` the finger motors' targets then, past the
    contacts — restored as they were, and with `grip_shares` (each finger's share of its
    motor effort then; empty: full effort), the fingers squeeze exactly as hard again;
    `picked_from` the world pose it stood at before it was picked up — the end states'
    "where it was" (close to, far from, resting), not the air where the hand holds it.
    """

    object_id: str
    grasp: Grasp
    object_in_hand: Pose
    hand_q_rad: HandQ
    finger_targets_rad: HandQ
    picked_from: Pose
    grip_shares: Mapping[str, float] = field(default_factory=dict)

    @property
    def held(self) -> Held:
        return Held(self.object_id, self.object_in_hand)


@dataclass(frozen=True)
class RobotState:
    """Where the robot is between runs: the arm's joints [rad] (`arm_joint_names` order) and
    what the hand holds (None: the hand is empty)."""

    arm_q_rad: tuple[float, ...]
    in_hand: InHand | None = None


class RobotWorld(ABC):
    """One scene with the arm and hand, for planning queries and physical execution."""

    scene: Scene
    arm_joint_names: tuple[str, ...]
    #: Identifies the robot model (arm and hand), e.g. to key capability maps.
    robot_hash: str

    @abstractmethod
    def arm_limits(self) -> tuple[Array, Array]:
        """Lower and upper joint limits [rad]."""

    @abstractmethod
    def hand_pose(self, q_arm: Array) -> Pose:
        """Forward kinematics: the hand frame in the world for arm joints `q_arm`."""

    @abstractmethod
    def inverse(
        self,
        hand_pose_world: Pose,
        seed: Array | None = None,
        tolerance_m: float = 1e-3,
        tolerance_rad: float = 0.01,
        quick: bool = False,
    ) -> Array | None:
        """Arm joints putting the hand frame at `hand_pose_world` (within the tolerances),
        inside the joint limits, or None; `quick` skips the refinement (for ranking maps)."""

    @abstractmethod
    def is_valid(
        self,
        q_arm: Array,
        hand_q: HandQ | None = None,
        held: Held | None = None,
        ignore: tuple[str, ...] = (),
        clearance_m: float = 0.0,
    ) -> bool:
        """No collision of arm, hand and `held` object with the table, the other objects
        (except those in `ignore`) or the arm itself; the held object also keeps
        `clearance_m` from the table and the other objects, and with nothing held the arm
        and hand keep it from the objects (not from the table)."""

    def in_the_way(
        self,
        q_arm: Array,
        hand_q: HandQ | None = None,
        held: Held | None = None,
        ignore: tuple[str, ...] = (),
    ) -> tuple[str, ...]:
        """What the configuration `is_valid` refuses collides with, for the errors that
        say why ("the table", an object's id, "the arm itself"); a world that cannot tell
        names nothing."""
        return ()

    def near(self, q_arm: Array, hand_q: HandQ | None, distance_m: float) -> tuple[str, ...]:
        """The objects (ids) the arm and hand come within `distance_m` of in this
        configuration, the table not counted; a world that cannot tell names nothing."""
        return ()

    @abstractmethod
    def arm_q(self) -> Array:
        """The arm's current joints."""

    @abstractmethod
    def object_pose(self, object_id: str) -> Pose:
        """The object's current pose (its frame in the world)."""

    @abstractmethod
    def inertial(self, object_id: str) -> Inertial:
        """The object's mass, centre of mass and friction as this world simulates them."""

    @abstractmethod
    def place_object(self, object_id: str, pose: Pose) -> None:
        """Stand the object at `pose` (world): where a planned step leaves it, for the steps
        planned after it."""

    def robot_visuals(self, q_arm: Array | None = None, hand_q: HandQ | None = None) -> list[Any]:
        """The robot as `nlmanip.stages.view.Visual`s for the views (none by default)."""
        return []

    def close(self) -> None:  # noqa: B027 - optional: a world may hold nothing to release
        """Release the physics client."""


@dataclass(frozen=True)
class PhysicsProgress:
    """How far the execution of a plan has come, for a person watching: phase `phase`
    (number `phase_number` of `phases`, counted from 1; 0 while the world settles before the
    first and after the last) after `simulated_s` of simulated time [s], of about
    `expected_s` [s] the whole run should take — an estimate, so `fraction` is capped."""

    phase: str
    phase_number: int
    phases: int
    simulated_s: float
    expected_s: float

    @property
    def fraction(self) -> float:
        return min(1.0, self.simulated_s / self.expected_s) if self.expected_s > 0 else 0.0


#: What a simulator tells while it runs (`Simulator.execute`'s `progress`).
ProgressReport = Callable[[PhysicsProgress], None]


class Simulator(ABC):
    """A simulate-stage component: builds `RobotWorld`s and executes motion plans in them."""

    name = "simulator"

    def __init__(self, context: object = None) -> None:
        self.context = context

    @abstractmethod
    def world(self, scene: Scene, hand: Hand, cache_dir: Any) -> RobotWorld:
        """A fresh world holding `scene`, the arm at its ready pose and `hand` on it."""

    @abstractmethod
    def execute(
        self,
        world: RobotWorld,
        plan: Any,
        start: RobotState | None = None,
        should_stop: Callable[[], bool] | None = None,
        progress: ProgressReport | None = None,
    ) -> SimulationOutcome:
        """Run `plan` (a `nlmanip.stages.motion.MotionPlan`) in physics and report how it went;
        `start` puts the arm there first and, with `start.in_hand`, the object in the closed
        hand (None: the plan's first joints, the hand open); where `world` already stands as
        `start` says (the run before ended there), the run goes on from it as it is. While it
        runs it asks `should_stop()` now and then (at least every 0.1 s of simulated time) and
        raises `nlmanip.errors.ExecutionCancelled` once that says yes; it tells `progress` a
        `PhysicsProgress` as each phase begins and now and then within it. `progress` is
        optional for a simulator to accept: one written without it still runs, unwatched."""


@dataclass(frozen=True)
class SimulationOutcome:
    """What the physics did (`CONTRACT.md`, `simulation`): settled poses and the checks."""

    success: bool
    failure: str | None
    initial_poses: Mapping[str, Pose]
    final_poses: Mapping[str, Pose]
    held: str | None
    trigger_pressed: bool
    tool_at_target: bool | None
    forbidden_contacts: tuple[dict[str, Any], ...] = ()
    simulated_s: float = 0.0
    details: Mapping[str, Any] = field(default_factory=dict)
    #: Where the run left the robot (the next run of a conversation starts there).
    robot_end: RobotState | None = field(default=None, compare=False)

    def digest(self) -> str:
        """A hash of the settled poses to the last bit, and what was held and pressed."""
        final = sorted((k, v.position, v.orientation) for k, v in self.final_poses.items())
        text = repr((final, self.held, self.trigger_pressed, self.forbidden_contacts))
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def to_json(self) -> dict[str, Any]:
        return {
            "success": self.success,
            "failure": self.failure,
            "initial_poses": {k: v.to_json() for k, v in self.initial_poses.items()},
            "final_poses": {k: v.to_json() for k, v in self.final_poses.items()},
            "held": self.held,
            "trigger_pressed": self.trigger_pressed,
            "tool_at_target": self.tool_at_target,
            "forbidden_contacts": list(self.forbidden_contacts),
        }
