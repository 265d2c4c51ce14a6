"""`PybulletGraspChecker`: a grasp tried on the hand alone, in a pybullet client of its own.

The hand (no arm: a fixed palm in free space) takes the grasp's approach shape round the
object floating where the grasp puts it, closes exactly as the executor closes a hand
(`FingerDrive`, the same overshoot past the contacts, the same balanced pick grip, the
trigger finger last on a device), and then gravity pulls on the object from six directions
in turn — the loads a carried object meets when the arm turns it. The grasp holds when the
object's frame moved less than `SLIP_M` in the hand over all of them and two parts of the
hand still touch it. Given the plane the object stands on, the fingers close on it standing
there, free under gravity, as the executor's close on an object on the table; the plane then
sinks away as a lift leaves it. Physics settings are the executor's (`world.py`).

Verdicts are cached per object geometry, hand and grasp (in memory, and as small JSON files
under the cache folder), so a grasp the planner proposes again costs nothing.
"""

from __future__ import annotations

import hashlib
import json
import time
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from nlmanip.atomic import write_atomic
from nlmanip.geometry import Pose, frame_along, rotation_matrix
from nlmanip.objectdb.catalog import ObjectEntry
from nlmanip.objectdb.ply import LABEL_A, read_ply
from nlmanip.stages.grasp import Grasp, SupportPlane
from nlmanip.stages.grasp_check import GraspCheckContext, GraspChecker, GraspVerdict
from nlmanip.stages.hand import Hand, HandModel
from nlmanip.stages.hand_urdf import hand_urdf
from nlmanip_sim_pybullet.contacts import TRIGGER_N, TRIGGER_S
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
#: The loads in free space, in the hand frame: gravity along each axis, both ways.
EVERY_SIDE: dict[str, Direction] = {
    "-z": (0.0, 0.0, -1.0), "+z": (0.0, 0.0, 1.0), "-x": (-1.0, 0.0, 0.0),
    "+x": (1.0, 0.0, 0.0), "-y": (0.0, -1.0, 0.0), "+y": (0.0, 1.0, 0.0),
}  # fmt: skip
#: A grasp that will be used with gravity one way is also loaded this far either side of it,
#: as a carried object is when the arm swings and stops [deg].
SWAY_DEG = 10.0
#: What holds the object in place while the fingers close, without a support [N].
HOLD_N = 200.0
#: A support sinks this far from under a closed hand's object, as a lift leaves the table [m].
SINK_M = 0.03
#: Part of the cache key: a change to how grasps are tried invalidates old verdicts.
TRIAL_VERSION = "5"


class PybulletGraspChecker(GraspChecker):
    """The hand alone closes on the object in pybullet; gravity then pulls it several ways."""

    name = "pybullet"

    def __init__(self, context: GraspCheckContext | None = None) -> None:
        super().__init__(context)
        self._verdicts: dict[str, GraspVerdict] = {}

    def check(
        self,
        grasp: Grasp,
        entry: ObjectEntry,
        hand: Hand,
        down_hand: tuple[float, float, float] | None = None,
        support: SupportPlane | None = None,
    ) -> GraspVerdict:
        loads = EVERY_SIDE if down_hand is None else _swaying(down_hand)
        key = _key(grasp, entry, hand.spec, loads, support)
        if key in self._verdicts:
            return self._verdicts[key]
        stored = self._stored(key)
        if stored is not None:
            self._verdicts[key] = stored
            return stored
        started = time.perf_counter()
        trial = _Trial(grasp, entry, hand.spec, self._urdf(hand.spec))
        try:
            holds, slip, why, simulated = trial.run(loads, support)
        finally:
            trial.close()
        verdict = GraspVerdict(
            holds, slip, why, len(loads), simulated, time.perf_counter() - started
        )
        self._verdicts[key] = verdict
        self._store(key, verdict)
        return verdict

    # --- the cache ------------------------------------------------------------------------------

    def _folder(self) -> Path | None:
        return None if self.context is None else self.context.cache_dir / "grasp_checks"

    def _stored(self, key: str) -> GraspVerdict | None:
        folder = self._folder()
        path = None if folder is None else folder / f"{key}.json"
        if path is None or not path.is_file():
            return None
        try:
            data = json.loads(path.read_text())
            return GraspVerdict(
                bool(data["holds"]), float(data["slip_m"]), data["why"], int(data["trials"]),
                cached=True,
            )  # fmt: skip
        except (OSError, ValueError, KeyError, TypeError):
            return None  # a damaged entry is tried again, and rewritten

    def _store(self, key: str, verdict: GraspVerdict) -> None:
        folder = self._folder()
        if folder is not None:
            # full precision: a verdict read back is the verdict that was found
            exact = {"holds": verdict.holds, "slip_m": verdict.slip_m, "why": verdict.why}
            write_atomic(folder / f"{key}.json", json.dumps({**exact, "trials": verdict.trials}))

    def _urdf(self, spec: HandModel) -> Path:
        text = hand_urdf(spec)
        digest = hashlib.sha256(text.encode()).hexdigest()[:16]
        folder = (self.context.cache_dir if self.context else Path(".cache")) / "robots"
        path = folder / f"hand_{spec.name}_{digest}.urdf"
        if not path.exists():
            write_atomic(path, text)
        return path


def _swaying(down: tuple[float, float, float]) -> dict[str, Direction]:
    """`down` and four directions `SWAY_DEG` either side of it, in the hand frame."""
    d = np.asarray(down, float) / np.linalg.norm(down)
    side = np.cross(d, [1.0, 0.0, 0.0] if abs(d[0]) < 0.9 else [0.0, 1.0, 0.0])
    side /= np.linalg.norm(side)
    other = np.cross(d, side)
    tilt = np.radians(SWAY_DEG)
    out: dict[str, Direction] = {"down": (float(d[0]), float(d[1]), float(d[2]))}
    for name, axis in (("a", side), ("b", -side), ("c", other), ("d", -other)):
        v = np.cos(tilt) * d + np.sin(tilt) * axis
        out[f"down swayed {name}"] = (float(v[0]), float(v[1]), float(v[2]))
    return out


def _key(
    grasp: Grasp,
    entry: ObjectEntry,
    spec: HandModel,
    loads: dict[str, Direction],
    support: SupportPlane | None,
) -> str:
    plane = None
    if support is not None:
        plane = tuple(round(v, 3) + 0.0 for v in (*support.normal_object, support.offset_m))
    text = repr(
        (
            TRIAL_VERSION,
            plane,
            sorted((k, tuple(round(v, 3) for v in d)) for k, d in loads.items()),
            entry.geometry_hash or entry.name,
            entry.mass_kg,
            spec.name,
            grasp.task,
            grasp.hand_pose_object,
            sorted(grasp.joints.items()),
            sorted(grasp.approach_joints.items()),
            sorted(c.finger for c in grasp.contacts),
        )
    )
    return hashlib.sha256(text.encode()).hexdigest()[:24]


class _Trial:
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
        if self.trigger_on_a:
            cloud = read_ply(entry.require_cloud())
            self.tree, self.labels = cKDTree(cloud.points_object), cloud.labels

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
