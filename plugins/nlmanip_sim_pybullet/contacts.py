"""Watching the hand's contacts during a run: forbidden touches, the trigger press, what is held.

Each contact point between a hand link and an object is looked up in the object's labelled
cloud: a finger on an area the task forbids (E always, A in a pick) is recorded once per
finger, label and phase; the trigger finger's force on A is integrated while it presses.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from nlmanip.objectdb.ply import LABEL_A, LABEL_E, read_ply
from nlmanip.stages.grasp import LABEL_NAMES
from nlmanip.stages.motion import MotionStep
from nlmanip_sim_pybullet.quiet import pb
from nlmanip_sim_pybullet.world import PybulletWorld

#: The trigger counts as pressed at this force on A [N] held this long [s] (CONTRACT.md).
TRIGGER_N = 2.0
TRIGGER_S = 0.2
#: A contact pressing less than this is a graze within pybullet's margin, not a touch [N].
TOUCH_N = 0.1


@dataclass
class Watch:
    """What the contact monitor has seen so far."""

    forbidden: list[dict[str, Any]] = field(default_factory=list)
    trigger_s: float = 0.0
    pressed: bool = False


class ContactWatch:
    """The hand's contacts in `world`, link by link (`finger_of_link`: link index → finger name,
    the palm included), and what they add up to (`seen`)."""

    def __init__(self, world: PybulletWorld) -> None:
        self.world = world
        self.seen = Watch()
        self.finger_of_link = _finger_links(world)
        self._labels: dict[str, tuple[cKDTree, NDArray[np.uint8]]] = {}

    def look(self, step: MotionStep, pressing: bool, elapsed_s: float) -> None:
        """Record the contacts on `step`'s object now; `pressing`: the trigger finger is
        pressing, and `elapsed_s` of it count towards the press if it pushes A hard enough."""
        assert step.object_id is not None
        w = self.world
        body = w.bodies[step.object_id]
        touches = [
            (finger, contact[6], contact[9])
            for contact in pb.getContactPoints(w.robot, body, physicsClientId=w.client)
            # within the contact margin but not pressing: not a touch
            if (finger := self.finger_of_link.get(contact[3])) is not None and contact[9] >= TOUCH_N
        ]
        force_on_a = 0.0
        if touches:
            tree, labels = self._labelled(step.object_id)
            local = w.object_pose(step.object_id).inverse().apply(np.array([t[1] for t in touches]))
            found = labels[tree.query(local)[1]]
            pick = step.grasp is not None and step.grasp.task == "pick"
            trigger = w.hand.spec.trigger_finger
            for (finger, _, force), label in zip(touches, found.tolist(), strict=True):
                if label == LABEL_E or (pick and label == LABEL_A):
                    entry = {
                        "finger": finger,
                        "label": LABEL_NAMES[label],
                        "object": step.object_id,
                        "phase": step.phase,
                    }
                    if entry not in self.seen.forbidden:
                        self.seen.forbidden.append(entry)
                if finger == trigger and label == LABEL_A:
                    force_on_a += force
        if pressing and force_on_a >= TRIGGER_N:
            self.seen.trigger_s += elapsed_s
            if self.seen.trigger_s >= TRIGGER_S:
                self.seen.pressed = True

    def in_hand(self, object_id: str) -> bool:
        """Whether two or more parts of the hand touch `object_id` (a finger and the thumb)."""
        w = self.world
        contacts = pb.getContactPoints(w.robot, w.bodies[object_id], physicsClientId=w.client)
        return len({self.finger_of_link.get(c[3]) for c in contacts} - {None}) >= 2

    def _labelled(self, object_id: str) -> tuple[cKDTree, NDArray[np.uint8]]:
        if object_id not in self._labels:
            cloud = read_ply(self.world.scene.get(object_id).entry.require_cloud())
            self._labels[object_id] = (cKDTree(cloud.points_object), cloud.labels)
        return self._labels[object_id]


def _finger_links(world: PybulletWorld) -> dict[int, str]:
    out = {world.palm: "palm"}
    for f in world.hand.spec.fingers:
        for joint in f.joints:
            out[world.link_index[f"{joint.name}_link"]] = f.name
    return out
