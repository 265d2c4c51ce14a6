"""One grasp tried on the hand alone in a pybullet client of its own (`Trial`): the physics
of `PybulletGraspChecker`'s verdicts.

The hand (no arm: a fixed palm, so the world frame is the hand frame) takes the grasp's
approach shape round the object where the grasp puts it and closes exactly as the executor
closes a hand (`FingerDrive`, `ramp_at`, the same overshoot past the contacts, the same
balanced pick grip, the trigger finger last on a device) — on the object held in place, or
standing on its support under gravity — then gravity pulls on it along each load in turn.
Physics settings are the executor's (`world.py`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from nlmanip.geometry import Pose, frame_along, rotation_matrix
from nlmanip.objectdb.catalog import ObjectEntry
from nlmanip.objectdb.ply import LABEL_A, LABEL_E, read_ply
from nlmanip.stages.grasp import LABEL_NAMES, Grasp, SupportPlane
from nlmanip.stages.hand import HandModel
from nlmanip_sim_pybullet.contacts import TOUCH_N, TRIGGER_N, TRIGGER_S
from nlmanip_sim_pybullet.execute import (
    CLOSE_S,
    OVERSHOOT,
    PICK_OVERSHOOT,
    PRESS_OVERSHOOT,
    SETTLE_S,
    TAIL_S,
)
from nlmanip_sim_pybullet.fingers import (
    FingerDrive,
    closing_targets,
    meeting_points,
    ramp_at,
)
from nlmanip_sim_pybullet.grip import grip_shares
from nlmanip_sim_pybullet.quiet import connect, pb
from nlmanip_sim_pybullet.world import FRICTION, GRAVITY_M_S2, SOLVER_ITERATIONS, TIME_STEP_S

#: The object may move this far in the hand over the trials and still count as held [m]:
#: grasps that carry their object through a whole run settle 1-4.5 cm from where they were
#: planned (the paper's six), so only a grasp sliding out of the hand is refused.
SLIP_M = 0.05
#: Each load lasts this long [s]: long enough for a slipping grasp to show it.
LOAD_S = 0.25
Direction = tuple[float, float, float]
#: What holds the object in place while the fingers close, without a support [N].
HOLD_N = 200.0
#: A support sinks this far from under a closed hand's object, as a lift leaves the table [m].
SINK_M = 0.03


class Trial:
    """One grasp on the hand alone: the palm fixed at the world origin (so the world frame is
    the hand frame), the object where the grasp holds it, no gravity until the hand has
    closed."""

    def __init__(self, grasp: Grasp, entry: ObjectEntry, spec: HandModel, urdf: Path) -> None:
        self.grasp, self.spec = grasp, spec
        self.c = connect()
        c = self.c
        pb.setGravity(0, 0, 0, physicsClientId=c)
        pb.setPhysicsEngineParameter(
            fixedTimeStep=TIME_STEP_S, numSolverIterations=SOLVER_ITERATIONS, physicsClientId=c
        )
        self.hand = pb.loadURDF(
            str(urdf),
            useFixedBase=True,
            flags=pb.URDF_USE_INERTIA_FROM_FILE | pb.URDF_IGNORE_VISUAL_SHAPES,
            physicsClientId=c,
        )
        joint_index, finger_joints = {}, {}
        for i in range(pb.getNumJoints(self.hand, physicsClientId=c)):
            joint_index[pb.getJointInfo(self.hand, i, physicsClientId=c)[1].decode()] = i
            pb.changeDynamics(
                self.hand, i, lateralFriction=FRICTION, frictionAnchor=1, physicsClientId=c
            )
        pb.changeDynamics(self.hand, -1, lateralFriction=FRICTION, physicsClientId=c)
        for f in spec.fingers:
            finger_joints[f.name] = [joint_index[j.name] for j in f.joints]
        self.joint_index = joint_index
        # the palm's link frame is the hand frame; pybullet places a base by its inertia
        inertia = pb.getDynamicsInfo(self.hand, -1, physicsClientId=c)
        palm_com = Pose(tuple(inertia[3]), tuple(inertia[4]))
        pb.resetBasePositionAndOrientation(
            self.hand, list(palm_com.position), list(palm_com.orientation), physicsClientId=c
        )
        assert entry.urdf_path is not None
        self.object = pb.loadURDF(
            str(entry.urdf_path),
            flags=pb.URDF_USE_INERTIA_FROM_FILE | pb.URDF_IGNORE_VISUAL_SHAPES,
            physicsClientId=c,
        )
        pb.changeDynamics(
            self.object, -1, lateralFriction=FRICTION, frictionAnchor=1, physicsClientId=c
        )
        info = pb.getDynamicsInfo(self.object, -1, physicsClientId=c)
        self.inertial = Pose(tuple(info[3]), tuple(info[4]))
        self.mass_kg = float(info[0])
        self.placed = grasp.hand_pose_object.inverse()  # the object frame in the hand frame
        com = self.placed.compose(self.inertial)
        pb.resetBasePositionAndOrientation(
            self.object, list(com.position), list(com.orientation), physicsClientId=c
        )
        shape = grasp.approach_joints or {f.name: tuple(f.open_q()) for f in spec.fingers}
        for f in spec.fingers:
            full = f.full_q(np.asarray(shape.get(f.name, f.open_q()), float))[0]
            for joint, value in zip(finger_joints[f.name], full, strict=True):
                pb.resetJointState(self.hand, joint, float(value), physicsClientId=c)
        self.fingers = FingerDrive(
            c,
            self.hand,
            spec,
            joint_index,
            finger_joints,
            {f.name: tuple(float(v) for v in shape.get(f.name, f.open_q())) for f in spec.fingers},
        )
        self.simulated_s = 0.0
        labels = {c.finger: c.label for c in grasp.contacts}
        self.trigger_on_a = labels.get(spec.trigger_finger) == "A"
        cloud = read_ply(entry.require_cloud())
        self.tree, self.labels = cKDTree(cloud.points_object), cloud.labels
        forbidden = [LABEL_E, LABEL_A] if grasp.task == "pick" else [LABEL_E]
        self.forbidden = np.isin(self.labels, forbidden)
        #: The first forbidden touch seen, as the judge words it ("index touched E"), or None.
        self.touched: str | None = None

    def run(
        self, loads: dict[str, Direction], support: SupportPlane | None = None
    ) -> tuple[bool, float, str | None, float]:
        """Close, then each load in turn: (held, worst slip [m], why not, simulated [s]).

        Without `support`, gravity comes on gradually along the first load, as an object's
        weight passes from the table to the hand while it is lifted, then turns smoothly to
        each of the others and back: a step load would shake loose a grasp that a lift never
        would. With it, the object stands on it under gravity while the fingers close, and
        its slip counts from where the grasp was planned."""
        names = list(loads)
        first = np.asarray(loads[names[0]], float)
        planned = np.asarray(self._object_pose().position)
        if support is None:
            closed, start = self._close_held(first)
        else:
            closed, start = self._close_standing(support, first), planned
        if closed is not None:
            return False, 0.0, closed, self.simulated_s
        if self.touched is not None:
            return False, 0.0, f"the {self.touched} as the hand closed", self.simulated_s
        worst = 0.0
        for name in names:
            direction = np.asarray(loads[name], float)
            if name != names[0]:
                self._turn(first, direction, LOAD_S / 2)
            self._simulate(LOAD_S / 2)
            slip = float(np.linalg.norm(np.asarray(self._object_pose().position) - start))
            worst = max(worst, slip)
            if not self._held():
                return False, worst, f"it fell out with gravity along {name}", self.simulated_s
            if slip > SLIP_M:
                why = f"it slipped {slip * 100:.1f} cm with gravity along {name}"
                return False, worst, why, self.simulated_s
            if name != names[0]:
                self._turn(direction, first, LOAD_S / 2)
        if self.grasp.task == "use" and self.trigger_on_a:
            if not self._pressed():
                why = "the trigger finger does not press A with 2 N as the hand holds it"
                return False, worst, why, self.simulated_s
            if not self._held():
                return False, worst, "it fell out as the trigger was pressed", self.simulated_s
        if self.touched is not None:
            return False, worst, f"the {self.touched}", self.simulated_s
        return True, worst, None, self.simulated_s

    def _close_held(self, first: np.ndarray) -> tuple[str | None, np.ndarray]:
        """The fingers close on the object held in place, then its weight comes on along
        `first` as the hold lets go: why it is not held (or None), and where the object was
        in the hand once closed."""
        # the object stays put while the fingers close, as it does standing on the table: a
        # floating one is pushed about by the first finger to touch it
        pose = self._object_pose().compose(self.inertial)
        hold = pb.createConstraint(
            self.object, -1, -1, -1, pb.JOINT_FIXED, [0, 0, 0], [0, 0, 0],
            list(pose.position), [0, 0, 0, 1], list(pose.orientation), physicsClientId=self.c,
        )  # fmt: skip
        self._close()
        closed = np.asarray(self._object_pose().position)
        if not self._held():
            return "the fingers closed without holding it", closed
        n = max(1, int(LOAD_S / TIME_STEP_S))
        for k in range(1, n + 1):
            pb.changeConstraint(hold, maxForce=HOLD_N * (1 - k / n), physicsClientId=self.c)
            pb.setGravity(*(GRAVITY_M_S2 * first * k / n), physicsClientId=self.c)
            self._step()
        pb.removeConstraint(hold, physicsClientId=self.c)
        return None, closed

    def _close_standing(self, support: SupportPlane, first: np.ndarray) -> str | None:
        """The object stands on `support` (object frame) under gravity while the fingers
        close; the support then sinks away and gravity turns to `first`. Why it is not
        held, or None."""
        c = self.c
        normal = rotation_matrix(self.placed.orientation) @ np.asarray(support.normal_object)
        on_plane = self.placed.apply(np.asarray(support.normal_object)[None] * support.offset_m)[0]
        half = 0.05
        slab = pb.createMultiBody(
            0,
            pb.createCollisionShape(pb.GEOM_BOX, halfExtents=[0.5, 0.5, half], physicsClientId=c),
            -1,
            list(on_plane - normal * half),
            list(Pose.from_matrix(_frame(normal)).orientation),
            physicsClientId=c,
        )
        pb.changeDynamics(slab, -1, lateralFriction=FRICTION, physicsClientId=c)
        down = -normal
        pb.setGravity(*(GRAVITY_M_S2 * down), physicsClientId=c)
        self._simulate(SETTLE_S)
        self._close()
        if not self._held():
            return "the fingers closed on it standing without holding it"
        n = max(1, int(LOAD_S / TIME_STEP_S))
        _, orientation = pb.getBasePositionAndOrientation(slab, physicsClientId=c)
        for k in range(1, n + 1):
            centre = on_plane - normal * (half + SINK_M * k / n)
            pb.resetBasePositionAndOrientation(slab, list(centre), orientation, physicsClientId=c)
            self._step()
        pb.removeBody(slab, physicsClientId=c)
        self._turn(down, first, LOAD_S / 2)
        return None

    def _pressed(self) -> bool:
        """The executor's press (`PRESS_OVERSHOOT` past the trigger contact, ramped over 0.2
        s) pushes A with `TRIGGER_N` for `TRIGGER_S` while gravity pulls down."""
        trigger = self.spec.trigger_finger
        f = self.spec.finger(trigger)
        q = np.asarray(self.grasp.joints[trigger], float)
        lo, hi = f.limits()
        press = np.clip(q + PRESS_OVERSHOOT * (q - f.open_q()), lo, hi)
        self._ramp({trigger: tuple(float(v) for v in press)}, 0.2)
        links = {self.joint_index[j.name] for j in f.joints}
        pressed_s = 0.0
        for _ in range(int(0.4 / TIME_STEP_S)):
            self._step()
            force = sum(
                contact[9]
                for contact in pb.getContactPoints(self.hand, self.object, physicsClientId=self.c)
                if contact[3] in links and self._on_a(contact[6])
            )
            pressed_s = pressed_s + TIME_STEP_S if force >= TRIGGER_N else 0.0
            if pressed_s >= TRIGGER_S:
                return True
        return False

    def _on_a(self, position_world: tuple[float, float, float]) -> bool:
        local = self._object_pose().inverse().apply(np.array([position_world]))[0]
        return bool(self.labels[self.tree.query(local)[1]] == LABEL_A)

    def _turn(self, start: np.ndarray, end: np.ndarray, seconds: float) -> None:
        """Gravity from `start` to `end` (unit directions, or zero) over `seconds`: a turn
        keeps the full weight, only the first ramp from zero grows it."""
        n = max(1, int(seconds / TIME_STEP_S))
        turning = float(np.linalg.norm(start)) > 1e-9
        for k in range(1, n + 1):
            g = (1 - k / n) * start + (k / n) * end
            if turning:
                g = g / float(np.linalg.norm(g))
            pb.setGravity(*(GRAVITY_M_S2 * g), physicsClientId=self.c)
            self._step()

    def _close(self) -> None:
        grasp, spec = self.grasp, self.spec
        labels = {c.finger: c.label for c in grasp.contacts}
        trigger = spec.trigger_finger
        last = trigger if grasp.task == "use" and labels.get(trigger) == "A" else None
        overshoot = PICK_OVERSHOOT if grasp.task == "pick" else OVERSHOOT
        if grasp.task == "pick":
            # the executor's balanced grip, for the weight as it hangs when standing
            weight = rotation_matrix(self.placed.orientation).T @ np.array(
                [0.0, 0.0, -GRAVITY_M_S2 * self.mass_kg]
            )
            fingers = tuple(f.name for f in spec.fingers)
            self.fingers.grip = grip_shares(
                grasp, fingers, weight, np.asarray(self.inertial.position), FRICTION * FRICTION
            )
        target = closing_targets(spec, grasp, overshoot, spare=last)
        holding = {n: v for n, v in target.items() if n != last}
        open_q = {f.name: tuple(float(v) for v in f.open_q()) for f in spec.fingers}
        via = meeting_points(grasp, self.fingers.targets, open_q, last)
        self._ramp(holding, CLOSE_S, via, overshoot)
        self._simulate(TAIL_S)
        if last is not None:
            self._ramp({last: target[last]}, CLOSE_S / 2)
            self._simulate(TAIL_S)

    def _ramp(
        self,
        target: dict[str, tuple[float, ...]],
        seconds: float,
        via: dict[str, tuple[float, ...]] | None = None,
        overshoot: float = 0.0,
    ) -> None:
        """As the executor ramps its fingers (`execute._Runner._ramp`)."""
        start = {f: np.asarray(self.fingers.measured(f)) for f in target}
        n = max(1, int(seconds / TIME_STEP_S))
        for k in range(1, n + 1):
            a = k / n
            self.fingers.set(ramp_at(start, target, a, via, overshoot))
            self._step()

    def _simulate(self, seconds: float) -> None:
        for _ in range(int(seconds / TIME_STEP_S)):
            self._step()

    def _step(self) -> None:
        self.fingers.drive()
        pb.stepSimulation(physicsClientId=self.c)
        self.simulated_s += TIME_STEP_S
        if self.touched is None:
            self._watch()

    def _watch(self) -> None:
        """Notes the first link pressing on an area the task forbids, as the executor's
        contact watch does: the judge fails a run on it however well the object is held."""
        touches = [
            (contact[3], contact[6])
            for contact in pb.getContactPoints(self.hand, self.object, physicsClientId=self.c)
            if contact[9] >= TOUCH_N
        ]
        if not touches:
            return
        local = self._object_pose().inverse().apply(np.array([t[1] for t in touches]))
        nearest = self.tree.query(local)[1]
        for (link, _), i in zip(touches, nearest.tolist(), strict=True):
            if self.forbidden[i]:
                self.touched = f"{self._part(link)} touched {LABEL_NAMES[int(self.labels[i])]}"
                return

    def _held(self) -> bool:
        """Two or more parts of the hand (palm, fingers) touch the object."""
        touching = {
            contact[3]
            for contact in pb.getContactPoints(self.hand, self.object, physicsClientId=self.c)
        }
        parts = {self._part(link) for link in touching}
        return len(parts) >= 2

    def _part(self, link: int) -> str:
        if link == -1:
            return "palm"
        name = pb.getJointInfo(self.hand, link, physicsClientId=self.c)[1].decode()
        return next((f.name for f in self.spec.fingers if name in {j.name for j in f.joints}), name)

    def _object_pose(self) -> Pose:
        position, orientation = pb.getBasePositionAndOrientation(
            self.object, physicsClientId=self.c
        )
        return Pose(tuple(position), tuple(orientation)).compose(self.inertial.inverse())

    def close(self) -> None:
        if pb.isConnected(self.c):
            pb.disconnect(self.c)


def _frame(z_axis: np.ndarray) -> np.ndarray:
    """A 4×4 transform whose rotation's +z is `z_axis` (a slab's top facing that way)."""
    out = np.eye(4)
    out[:3, :3] = frame_along(z_axis, 0.0)
    return out
