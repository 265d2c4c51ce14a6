"""Stage `grasp`: a task-constrained multi-finger grasp on an object's labelled cloud (§4.2).

All positions are in the *object frame* (that of `cloud.ply`), metres; normals are the outward
surface normals at the contacts. `GraspPlanner` is the component; `GraspRequest` carries what it
needs: the cloud with its A/E/F labels, the object's kind, the task, the hand and (from the
motion stage's capability map, later) the approach directions it may use.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from nlmanip.errors import DegenerateCloud, UnknownKind, UnknownTask
from nlmanip.geometry import Pose
from nlmanip.objectdb.ply import LabelledCloud
from nlmanip.stages.hand import Hand
from nlmanip.stages.parse import OBJECT_KINDS

TASKS = ("pick", "use")
LABEL_NAMES = {0: "F", 1: "A", 2: "E"}
DEFAULT_FRICTION = 0.5


@dataclass(frozen=True)
class Contact:
    """A fingertip contact: `position_object` on the surface [m], outward `normal_object`."""

    finger: str
    position_object: tuple[float, float, float]
    normal_object: tuple[float, float, float]
    label: str

    def to_json(self) -> dict[str, Any]:
        return {
            "finger": self.finger,
            "position": [round(v, 5) for v in self.position_object],
            "normal": [round(v, 4) for v in self.normal_object],
            "label": self.label,
        }


@dataclass(frozen=True)
class GraspRegions:
    """Stage `regions` for one hand pose: cloud indices each finger may reach (R) and may
    touch for the task (G1 or G2), as the views show them; `contact_regions` each finger's
    independent contact region (ICR) when the planner reports it (the views otherwise show
    the graspable points around the chosen contact)."""

    hand_pose_object: Pose
    reachable: Mapping[str, NDArray[np.int64]]
    graspable: Mapping[str, NDArray[np.int64]]
    contact_regions: Mapping[str, NDArray[np.int64]] = field(default_factory=dict)


@dataclass(frozen=True)
class Grasp:
    """A planned grasp: where the hand goes, how its fingers close, and how good it is.

    `hand_pose_object` is the hand frame in the object frame; `joints` the actuated joint values
    per finger; `epsilon` the Ferrari–Canny L1 quality (> 0: force closure); `regions` the size
    (cloud points) of each finger's independent contact region; `areas` the stage `regions`
    output (R and G per finger) at the chosen hand pose, for the views; `approach_joints`
    a pre-shape (each touching finger's tip a little out from its contact along the normal,
    or half-way from open where there is no room) the hand may approach in where an open hand
    does not fit (empty: approach open).
    """

    object: str
    task: str
    hand: str
    friction: float
    hand_pose_object: Pose
    joints: Mapping[str, tuple[float, ...]]
    contacts: tuple[Contact, ...]
    epsilon: float
    regions: tuple[tuple[str, int], ...]
    time_s: float = 0.0
    planner: str = ""
    areas: GraspRegions | None = field(default=None, repr=False, compare=False)
    approach_joints: Mapping[str, tuple[float, ...]] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return {
            "object": self.object,
            "task": self.task,
            "hand": self.hand,
            "friction": self.friction,
            "frame": "object",
            "contacts": [c.to_json() for c in self.contacts],
            "epsilon": round(self.epsilon, 5),
            "regions": [{"finger": f, "points": n} for f, n in self.regions],
            "hand_pose": self.hand_pose_object.to_json(),
            "joints": {f: [round(v, 4) for v in q] for f, q in self.joints.items()},
            "time_s": round(self.time_s, 4),
        }


def same_grasp(a: Grasp, b: Grasp) -> bool:
    """The same grasp of the same object for the same task, planned twice: its hand pose in
    the object frame within a millimetre and about a twentieth of a degree."""
    if (a.object, a.task, a.hand) != (b.object, b.task, b.hand):
        return False
    pa, pb = a.hand_pose_object, b.hand_pose_object
    near = max(abs(x - y) for x, y in zip(pa.position, pb.position, strict=True)) < 1e-3
    turned = abs(sum(x * y for x, y in zip(pa.orientation, pb.orientation, strict=True)))
    return near and turned > 1.0 - 1e-6


def press_capacity_n(grasp: Grasp, contact: Contact, hand: Hand) -> float:
    """What `contact`'s finger can press into the object there at the grasp's joints [N]
    (`Finger.press_capacity_n` along the inward normal; inf where the grasp has no joints for
    that finger)."""
    if contact.finger not in grasp.joints:
        return float("inf")
    to_hand = grasp.hand_pose_object.matrix()[:3, :3].T
    inward = to_hand @ -np.asarray(contact.normal_object, float)
    finger = hand.spec.finger(contact.finger)
    return finger.press_capacity_n(np.asarray(grasp.joints[contact.finger], float), inward)


@dataclass(frozen=True)
class SupportPlane:
    """The surface the object rests on (a table top), in the object frame: points p with
    `normal_object · p < offset_m` lie inside it. A hand must keep its links above it — a
    knife lying flat is grasped from above, fingertips just clear of the table."""

    normal_object: tuple[float, float, float]
    offset_m: float

    @staticmethod
    def under(pose: Pose, height_m: float = 0.0) -> SupportPlane:
        """The horizontal plane at world height `height_m` below an object at `pose`."""
        r = Pose((0.0, 0.0, 0.0), pose.orientation).inverse()
        n = r.apply(np.array([[0.0, 0.0, 1.0]]))[0]
        offset = height_m - float(pose.position[2])
        return SupportPlane((float(n[0]), float(n[1]), float(n[2])), offset)

    def height_m(self, points_object: NDArray[np.float64]) -> NDArray[np.float64]:
        """Signed height (N,) of points above the plane [m]."""
        return points_object @ np.asarray(self.normal_object) - self.offset_m


@dataclass(frozen=True)
class GraspRequest:
    """What to grasp and how: `approach_object` (K, 3) unit vectors along the hand's +z in the
    object frame, or None to sample directions all around (an object alone in free space);
    `support` the plane the object stands on, which the hand must stay above (None: none);
    `edge_contacts`: where no grasp puts its fingertips on the object's faces, also offer its
    convex edges (a planner that cannot ignores it)."""

    object: str
    cloud: LabelledCloud
    kind: str
    task: str
    hand: Hand
    hand_name: str
    friction: float = DEFAULT_FRICTION
    approach_object: NDArray[np.float64] | None = field(default=None, repr=False)
    seed: int = 0
    support: SupportPlane | None = None
    edge_contacts: bool = False

    def __post_init__(self) -> None:
        # Checked once here so that no grasp planner has to guard against a request it could
        # not make sense of; the contract tests hold every planner to typed errors.
        if self.task not in TASKS:
            raise UnknownTask(self.task, TASKS)
        if self.kind not in OBJECT_KINDS:
            raise UnknownKind(self.kind, OBJECT_KINDS)
        if len(self.cloud) == 0:
            raise DegenerateCloud(0, f"there is nothing of {self.object!r} to grasp")


class GraspPlanner(ABC):
    """A grasp-stage component: `plan(request)` → the best `Grasp`, or `NoGraspFound` (why)."""

    name = "grasp"

    def __init__(self, context: object = None) -> None:
        self.context = context

    @abstractmethod
    def plan(self, request: GraspRequest) -> Grasp:
        """A force-closure grasp meeting the task's area constraints."""
