"""`PybulletWorld`: a scene, the table and the arm with its hand in one pybullet client.

Each world owns its client (DIRECT: no window, no module-global state), so several can live in
one process — the planner's worker keeps one for collision checks while the executor runs
another. Physics settings are those that made friction-only grasps hold (DESIGN.md): 1/240 s
steps, 150 solver iterations while the hand touches something, friction anchors and lateral
friction 1.0 on the hand and the objects (pybullet multiplies the two bodies' coefficients).
Objects may sleep (`rest`); the robot never does.
"""

from __future__ import annotations

from itertools import combinations
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from nlmanip.errors import ResourceMissing
from nlmanip.geometry import Pose
from nlmanip.scene import Scene
from nlmanip.stages.hand import Hand
from nlmanip.stages.simulate import HandQ, Held, Inertial, RobotWorld
from nlmanip.stages.view import Visual
from nlmanip_sim_pybullet.kinematics import ArmKinematics
from nlmanip_sim_pybullet.quiet import connect, pb
from nlmanip_sim_pybullet.robot_urdf import (
    ARM_JOINTS,
    PALM_LINK,
    READY_Q,
    robot_model_hash,
    write_robot_urdf,
)

Array = NDArray[np.float64]
TIME_STEP_S = 1 / 240
SOLVER_ITERATIONS = 150
FRICTION = 1.0
#: The floor, this far below the table top: an object knocked off the table lands there, as it
#: would in a room, instead of falling for ever (a drill once ended 70 m down) [m].
FLOOR_BELOW_TOP_M = 0.75
FLOOR_HALF_M = 3.0
GRAVITY_M_S2 = 9.81
#: Penetration deeper than this is a collision [m] (resting contact is not).
PENETRATION_M = 0.002
#: Arm links that can hit the hand or the held object (the forearm and below).
ARM_LINKS_CHECKED = tuple(f"panda_link{i}" for i in range(0, 6))


class PybulletWorld(RobotWorld):
    """A loaded scene: `robot` body, `bodies` by object id, the table; see `RobotWorld`."""

    def __init__(self, scene: Scene, hand: Hand, cache_dir: Path) -> None:
        self.scene = scene
        self.hand = hand
        self.arm_joint_names = ARM_JOINTS
        self.client = connect()
        try:
            self._load(cache_dir)
        except Exception:
            pb.disconnect(self.client)
            raise

    # --- building --------------------------------------------------------------------------

    def _load(self, cache_dir: Path) -> None:
        c = self.client
        pb.setGravity(0, 0, -GRAVITY_M_S2, physicsClientId=c)
        pb.setPhysicsEngineParameter(
            fixedTimeStep=TIME_STEP_S, numSolverIterations=SOLVER_ITERATIONS, physicsClientId=c
        )
        t = self.scene.table
        half = [s / 2 for s in t.size]
        shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=c)
        visual = pb.createVisualShape(
            pb.GEOM_BOX, halfExtents=half, rgbaColor=[0.75, 0.65, 0.5, 1], physicsClientId=c
        )
        self.table = pb.createMultiBody(0, shape, visual, list(t.center), physicsClientId=c)
        pb.changeDynamics(self.table, -1, lateralFriction=FRICTION, physicsClientId=c)
        urdf = write_robot_urdf(self.hand.spec, cache_dir)
        self.robot_hash = robot_model_hash(self.hand.spec)
        # no visual meshes: parsing the Panda's took 0.3 s of every world; the views get
        # them from a ghost loaded on first use (`robot_visuals`)
        self._urdf = urdf
        self._ghost: int | None = None
        self.robot = pb.loadURDF(
            str(urdf),
            useFixedBase=True,
            flags=pb.URDF_USE_INERTIA_FROM_FILE
            | pb.URDF_USE_SELF_COLLISION
            | pb.URDF_IGNORE_VISUAL_SHAPES,
            physicsClientId=c,
        )
        self.joint_index: dict[str, int] = {}
        self.link_index: dict[str, int] = {}
        for i in range(pb.getNumJoints(self.robot, physicsClientId=c)):
            info = pb.getJointInfo(self.robot, i, physicsClientId=c)
            self.joint_index[info[1].decode()] = i
            self.link_index[info[12].decode()] = i
        self.arm = [self.joint_index[j] for j in ARM_JOINTS]
        self.palm = self.link_index[PALM_LINK]
        self.hand_links = [i for i in self.link_index.values() if i >= self.palm]
        self._hand_set = set(self.hand_links)
        self.finger_joints = {
            f.name: [self.joint_index[j.name] for j in f.joints] for f in self.hand.spec.fingers
        }
        # driven all the time, the robot never sleeps; what it touches wakes up
        pb.changeDynamics(
            self.robot, -1, activationState=pb.ACTIVATION_STATE_DISABLE_SLEEPING, physicsClientId=c
        )
        for link in self.hand_links:
            pb.changeDynamics(
                self.robot, link, lateralFriction=FRICTION, frictionAnchor=1, physicsClientId=c
            )
        self.bodies: dict[str, int] = {}
        self._inertial: dict[str, Pose] = {}  # each body's centre-of-mass frame in its own
        for obj in self.scene:
            if obj.entry.urdf_path is None or not obj.entry.urdf_path.is_file():
                raise ResourceMissing(
                    f"{obj.name} has no object.urdf in {obj.entry.folder}; "
                    "rebuild it with scripts/build_objects.py"
                )
            body = pb.loadURDF(
                str(obj.entry.urdf_path),
                list(obj.pose.position),
                list(obj.pose.orientation),
                flags=pb.URDF_USE_INERTIA_FROM_FILE,
                physicsClientId=c,
            )
            pb.changeDynamics(
                body,
                -1,
                lateralFriction=FRICTION,
                frictionAnchor=1,
                activationState=pb.ACTIVATION_STATE_ENABLE_SLEEPING,
                physicsClientId=c,
            )
            self.bodies[obj.id] = body
            info = pb.getDynamicsInfo(body, -1, physicsClientId=c)
            self._inertial[obj.id] = Pose(tuple(info[3]), tuple(info[4]))
        # a slab, not an infinite plane, and made last: nothing on the table meets it even in
        # the broad phase, so the contacts solved there are the same as without a floor (the
        # knife lying flat, held by friction alone, dropped with a plane)
        slab = pb.createCollisionShape(
            pb.GEOM_BOX, halfExtents=[FLOOR_HALF_M, FLOOR_HALF_M, 0.01], physicsClientId=c
        )
        floor_z = t.top_z - FLOOR_BELOW_TOP_M - 0.01
        self.floor = pb.createMultiBody(0, slab, -1, [0.0, 0.0, floor_z], physicsClientId=c)
        self._filter_self_collisions()
        self.kinematics = ArmKinematics(
            self.client, self.robot, self.arm, self.palm, np.array(READY_Q)
        )
        self.reset_robot(np.array(READY_Q))

    # --- state -----------------------------------------------------------------------------

    def reset_robot(self, q_arm: Array, hand_q: HandQ | None = None) -> None:
        """Teleport the arm (and fingers; open by default) — planning only, never mid-run."""
        self.kinematics.set(q_arm)
        self.set_hand(hand_q or self.open_hand())

    def open_hand(self) -> dict[str, tuple[float, ...]]:
        """Every finger at its open configuration (`Finger.open_q`)."""
        return {f.name: tuple(float(v) for v in f.open_q()) for f in self.hand.spec.fingers}

    def set_hand(self, hand_q: HandQ) -> None:
        for f in self.hand.spec.fingers:
            if f.name not in hand_q:
                continue
            full = f.full_q(np.asarray(hand_q[f.name], float))[0]
            for joint, value in zip(self.finger_joints[f.name], full, strict=True):
                pb.resetJointState(self.robot, joint, float(value), physicsClientId=self.client)

    def arm_limits(self) -> tuple[Array, Array]:
        return self.kinematics.lower, self.kinematics.upper

    def hand_pose(self, q_arm: Array) -> Pose:
        return self.kinematics.forward(q_arm)

    def inverse(
        self,
        hand_pose_world: Pose,
        seed: Array | None = None,
        tolerance_m: float = 1e-3,
        tolerance_rad: float = 0.01,
        quick: bool = False,
    ) -> Array | None:
        return self.kinematics.inverse(hand_pose_world, seed, tolerance_m, tolerance_rad, quick)

    def arm_q(self) -> Array:
        return self.kinematics.current()

    def object_pose(self, object_id: str) -> Pose:
        # pybullet reports a body by its centre-of-mass frame; the object frame is the URDF's
        position, orientation = pb.getBasePositionAndOrientation(
            self.bodies[object_id], physicsClientId=self.client
        )
        com = Pose(tuple(position), tuple(orientation))
        return com.compose(self._inertial[object_id].inverse())

    def inertial(self, object_id: str) -> Inertial:
        mass = pb.getDynamicsInfo(self.bodies[object_id], -1, physicsClientId=self.client)[0]
        com = self._inertial[object_id].position
        # pybullet multiplies the two bodies' coefficients: finger and object are both FRICTION
        return Inertial(float(mass), (com[0], com[1], com[2]), FRICTION * FRICTION, GRAVITY_M_S2)

    def place_object(self, object_id: str, pose: Pose) -> None:
        com = pose.compose(self._inertial[object_id])
        pb.resetBasePositionAndOrientation(
            self.bodies[object_id],
            list(com.position),
            list(com.orientation),
            physicsClientId=self.client,
        )

    def rest(self, keep_awake: tuple[str, ...] = ()) -> None:
        """Put every object but `keep_awake` to sleep where it stands (execution only: a
        sleeping object is not collision-checked against another sleeping one). Asleep, an
        object costs the solver nothing until something comes near it — the hand, a falling
        object — and wakes it; awake, a plate resting on the table is 200 contact rows at
        every step."""
        for oid, body in self.bodies.items():
            if oid not in keep_awake:
                pb.changeDynamics(
                    body, -1, activationState=pb.ACTIVATION_STATE_SLEEP, physicsClientId=self.client
                )

    # --- collision checks --------------------------------------------------------------------

    def is_valid(
        self,
        q_arm: Array,
        hand_q: HandQ | None = None,
        held: Held | None = None,
        ignore: tuple[str, ...] = (),
        clearance_m: float = 0.0,
    ) -> bool:
        if self.collisions(q_arm, hand_q, held, ignore, first_only=True):
            return False
        if clearance_m <= 0:
            return True
        skip = {self.bodies[i] for i in ignore if i in self.bodies}
        if held is None:
            # the arm and hand, from the objects only: a hand reaching low over the table
            # knocks nothing over
            return self._clear_of(self.robot, self._objects_but(skip), clearance_m)
        body = self.bodies[held.object_id]
        others = [self.table, *self._objects_but(skip | {body})]
        return self._clear_of(body, others, clearance_m)

    def near(self, q_arm: Array, hand_q: HandQ | None, distance_m: float) -> tuple[str, ...]:
        self.collisions(q_arm, hand_q, first_only=True)  # places the arm and hand
        return tuple(
            sorted(
                i for i, b in self.bodies.items() if not self._clear_of(self.robot, [b], distance_m)
            )
        )

    def _objects_but(self, skip: set[int]) -> list[int]:
        return [b for b in self.bodies.values() if b not in skip]

    def _clear_of(self, body: int, others: list[int], clearance_m: float) -> bool:
        """`body` (placed by the last `collisions` call) is `clearance_m` from each of
        `others`."""
        return not any(
            pb.getClosestPoints(body, other, clearance_m, physicsClientId=self.client)
            for other in others
        )

    def collisions(
        self,
        q_arm: Array,
        hand_q: HandQ | None = None,
        held: Held | None = None,
        ignore: tuple[str, ...] = (),
        first_only: bool = False,
    ) -> list[tuple[str, str, float]]:
        """What collides in this configuration: (what, with what, depth [m]) — all of it,
        or just the first when `first_only`."""
        c = self.client
        self.kinematics.set(q_arm)
        if hand_q is not None:
            self.set_hand(hand_q)
        held_body = -2
        if held is not None:
            held_body = self.bodies[held.object_id]
            pose = self.hand_pose(q_arm).compose(held.object_in_hand)
            self.place_object(held.object_id, pose)
        pb.performCollisionDetection(physicsClientId=c)
        skip = {self.bodies[i] for i in ignore if i in self.bodies}
        found: list[tuple[str, str, float]] = []
        # one query for everything the robot touches: self pairs are filtered at load time
        for contact in pb.getContactPoints(bodyA=self.robot, physicsClientId=c):
            if contact[8] >= -PENETRATION_M or contact[2] in skip:
                continue
            if contact[2] == held_body and contact[3] in self._hand_set:
                continue  # the hand holds it
            found.append(
                (
                    self._name(self.robot, contact[3]),
                    self._name(contact[2], contact[4]),
                    -contact[8],
                )
            )
            if first_only:
                return found
        if held is not None:
            for contact in pb.getContactPoints(bodyA=held_body, physicsClientId=c):
                if contact[8] < -PENETRATION_M and contact[2] not in (self.robot, *skip):
                    found.append((held.object_id, self._name(contact[2], contact[4]), -contact[8]))
                    if first_only:
                        return found
        return found

    def in_the_way(
        self,
        q_arm: Array,
        hand_q: HandQ | None = None,
        held: Held | None = None,
        ignore: tuple[str, ...] = (),
    ) -> tuple[str, ...]:
        hit = {self._said(other) for _, other, _ in self.collisions(q_arm, hand_q, held, ignore)}
        return tuple(sorted(hit))

    def _said(self, name: str) -> str:
        """A collision partner as a person reads it: an arm link hit by the hand or the held
        object is the arm in its own way; the floor below counts as the table."""
        if name in self.link_index or name == "panda_link0":
            return "the arm itself"
        return "the table" if name in ("table", "floor") else name

    def _name(self, body: int, link: int) -> str:
        if body == self.table:
            return "table"
        if body == self.floor:
            return "floor"
        if body == self.robot:
            if link == -1:
                return "panda_link0"
            return next((n for n, i in self.link_index.items() if i == link), f"link {link}")
        return next((oid for oid, b in self.bodies.items() if b == body), f"body {body}")

    def _filter_self_collisions(self) -> None:
        """Self-collision only where it can happen: the forearm and below against the hand,
        and arm links two or more joints apart; neighbours and the fingers among themselves
        touch by construction."""
        c = self.client
        arm_links = [-1, *self.arm]
        low = {-1, *(self.link_index[n] for n in ARM_LINKS_CHECKED if n in self.link_index)}
        hand = set(self.hand_links)
        links = [-1, *self.link_index.values()]
        order = {link: k for k, link in enumerate(arm_links)}
        for a, b in combinations(links, 2):
            wanted = (a in low and b in hand) or (b in low and a in hand)
            if a in order and b in order and abs(order[a] - order[b]) > 2:
                wanted = True
            if not wanted:
                pb.setCollisionFilterPair(self.robot, self.robot, a, b, 0, physicsClientId=c)

    def robot_visuals(
        self, q_arm: Array | None = None, hand_q: HandQ | None = None
    ) -> list[Visual]:
        """The arm and hand as drawable pieces at `q_arm` (default: as they are)."""
        c = self.client
        if q_arm is not None:
            self.kinematics.set(q_arm)
        if hand_q is not None:
            self.set_hand(hand_q)
        ghost = self._posed_ghost()
        out = []
        for k, shape in enumerate(pb.getVisualShapeData(ghost, physicsClientId=c)):
            link, kind, dims, mesh = shape[1], shape[2], shape[3], shape[4].decode()
            if link == -1:
                base = pb.getBasePositionAndOrientation(ghost, physicsClientId=c)
                frame = Pose(tuple(base[0]), tuple(base[1]))
            else:
                state = pb.getLinkState(
                    ghost, link, computeForwardKinematics=True, physicsClientId=c
                )
                frame = Pose(tuple(state[4]), tuple(state[5]))
            pose = frame.compose(Pose(tuple(shape[5]), tuple(shape[6])))
            r, g, b, a = (float(v) for v in shape[7])
            rgba = (r, g, b, a)
            name = f"{self._name(self.robot, link)}_{k}"
            if kind == pb.GEOM_MESH and mesh:
                scale = (float(dims[0]), float(dims[1]), float(dims[2]))
                out.append(Visual(name, "mesh", (), pose, rgba, Path(mesh), scale))
            elif kind == pb.GEOM_BOX:
                out.append(Visual(name, "box", tuple(dims), pose, rgba))
            elif kind == pb.GEOM_SPHERE:
                out.append(Visual(name, "sphere", (dims[0],), pose, rgba))
            elif kind in (pb.GEOM_CYLINDER, pb.GEOM_CAPSULE):
                out.append(Visual(name, "capsule", (dims[1], dims[0]), pose, rgba))
        return out

    def _posed_ghost(self) -> int:
        """The robot with its visual meshes and no collision shapes, in the physics robot's
        joint angles: it never touches anything, and drawing needs nothing else of it."""
        c = self.client
        if self._ghost is None:
            self._ghost = pb.loadURDF(
                str(self._urdf),
                useFixedBase=True,
                flags=pb.URDF_IGNORE_COLLISION_SHAPES,
                physicsClientId=c,
            )
        joints = list(range(pb.getNumJoints(self.robot, physicsClientId=c)))
        angles = [state[0] for state in pb.getJointStates(self.robot, joints, physicsClientId=c)]
        for joint, angle in zip(joints, angles, strict=True):
            pb.resetJointState(self._ghost, joint, angle, physicsClientId=c)
        return self._ghost

    def close(self) -> None:
        if pb.isConnected(self.client):
            pb.disconnect(self.client)
