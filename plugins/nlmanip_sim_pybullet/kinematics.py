"""Arm kinematics on a pybullet body: forward to the palm, and IK that is actually accurate.

pybullet's `calculateInverseKinematics` alone is often centimetres off for grasp poses (a median
67 mm here, DESIGN.md); a few damped-least-squares steps on `calculateJacobian` bring it under
a millimetre. Several seeds are tried (the given one, the ready pose, pybullet's own answer).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from nlmanip.geometry import Pose, rotation_matrix
from nlmanip_sim_pybullet.quiet import pb

Array = NDArray[np.float64]
POSITION_TOLERANCE_M = 1e-3
ANGLE_TOLERANCE_RAD = 0.01
DLS_STEPS = 40
DAMPING = 0.02


class ArmKinematics:
    """FK and IK of the arm joints `arm` of `body`, for the frame of link `tip`."""

    def __init__(self, client: int, body: int, arm: list[int], tip: int, ready: Array) -> None:
        self.client, self.body, self.arm, self.tip = client, body, arm, tip
        self.ready = np.asarray(ready, float)
        info = [pb.getJointInfo(body, j, physicsClientId=client) for j in arm]
        self.lower = np.array([i[8] for i in info])
        self.upper = np.array([i[9] for i in info])
        self.movable = [
            j
            for j in range(pb.getNumJoints(body, physicsClientId=client))
            if pb.getJointInfo(body, j, physicsClientId=client)[2] != pb.JOINT_FIXED
        ]
        self._arm_columns = [self.movable.index(j) for j in arm]

    def set(self, q: Array) -> None:
        pb.resetJointStatesMultiDof(
            self.body,
            self.arm,
            [[float(v)] for v in q],
            physicsClientId=self.client,
        )

    def current(self) -> Array:
        states = pb.getJointStates(self.body, self.arm, physicsClientId=self.client)
        return np.array([s[0] for s in states])

    def forward(self, q: Array) -> Pose:
        self.set(q)
        return self.measured()

    def measured(self) -> Pose:
        """The tip's pose where the joints stand now, the simulation left as it is (`forward`
        puts the joints there, which stops them)."""
        state = pb.getLinkState(
            self.body, self.tip, computeForwardKinematics=True, physicsClientId=self.client
        )
        return Pose(tuple(state[4]), tuple(state[5]))

    def inverse(
        self,
        target: Pose,
        seed: Array | None = None,
        tolerance_m: float = POSITION_TOLERANCE_M,
        tolerance_rad: float = ANGLE_TOLERANCE_RAD,
        quick: bool = False,
    ) -> Array | None:
        """Joints reaching `target`, tried from `seed` and then from the ready pose: pybullet's
        solver depends strongly on where it starts."""
        saved = self.current()
        starts = [np.asarray(seed, float)] if seed is not None else []
        starts.append(self.ready)
        try:
            for start in starts:
                guess = self._pybullet_ik(target, start)
                if quick:  # pybullet's IK alone, checked: good enough to rank maps, and fast
                    if self._within(target, guess, tolerance_m, tolerance_rad):
                        return guess
                    continue
                for q0 in (guess, start):
                    q = self._refine(target, q0, tolerance_m, tolerance_rad)
                    if q is not None:
                        return q
            return None
        finally:
            self.set(saved)

    def _pybullet_ik(self, target: Pose, rest: Array) -> Array:
        self.set(rest)
        solution = pb.calculateInverseKinematics(
            self.body,
            self.tip,
            list(target.position),
            list(target.orientation),
            lowerLimits=list(self.lower),
            upperLimits=list(self.upper),
            jointRanges=list(self.upper - self.lower),
            restPoses=list(rest),
            maxNumIterations=100,
            residualThreshold=1e-4,
            physicsClientId=self.client,
        )
        return np.clip(np.array([solution[i] for i in self._arm_columns]), self.lower, self.upper)

    def _refine(
        self, target: Pose, q0: Array, tolerance_m: float, tolerance_rad: float
    ) -> Array | None:
        goal_p = np.asarray(target.position)
        goal_r = rotation_matrix(target.orientation)
        q = np.clip(q0, self.lower, self.upper)
        for k in range(DLS_STEPS):
            pose = self.forward(q)
            err_p = goal_p - np.asarray(pose.position)
            err_r = _rotation_error(goal_r, rotation_matrix(pose.orientation))
            if np.linalg.norm(err_p) < tolerance_m * 0.5 and np.linalg.norm(err_r) < (
                tolerance_rad * 0.5
            ):
                return q
            if k == DLS_STEPS // 4 and np.linalg.norm(err_p) > 0.1:
                return None  # not converging: the pose is out of reach
            jac = self._jacobian(q)
            err = np.concatenate([err_p, err_r])
            step = jac.T @ np.linalg.solve(jac @ jac.T + DAMPING**2 * np.eye(6), err)
            q = np.clip(q + step, self.lower, self.upper)
        return q if self._within(target, q, tolerance_m, tolerance_rad) else None

    def _within(self, target: Pose, q: Array, tolerance_m: float, tolerance_rad: float) -> bool:
        pose = self.forward(q)
        error_p = np.linalg.norm(np.asarray(target.position) - np.asarray(pose.position))
        error_r = _rotation_error(
            rotation_matrix(target.orientation), rotation_matrix(pose.orientation)
        )
        return bool(error_p < tolerance_m and np.linalg.norm(error_r) < tolerance_rad)

    def _jacobian(self, q: Array) -> Array:
        states = pb.getJointStates(self.body, self.movable, physicsClientId=self.client)
        positions = [s[0] for s in states]
        for column, value in zip(self._arm_columns, q, strict=True):
            positions[column] = float(value)
        zeros = [0.0] * len(positions)
        linear, angular = pb.calculateJacobian(
            self.body, self.tip, [0, 0, 0], positions, zeros, zeros, physicsClientId=self.client
        )
        jac = np.vstack([np.asarray(linear), np.asarray(angular)])
        return jac[:, self._arm_columns]


def _rotation_error(goal: Array, current: Array) -> Array:
    """Axis-angle vector (world frame) rotating `current` onto `goal`."""
    r = goal @ current.T
    angle = np.arccos(np.clip((np.trace(r) - 1) / 2, -1.0, 1.0))
    if angle < 1e-9:
        return np.zeros(3)
    axis = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    norm = np.linalg.norm(axis)
    if norm < 1e-9:  # 180°: any axis of the symmetric part
        w, v = np.linalg.eigh((r + np.eye(3)) / 2)
        return np.pi * v[:, int(np.argmax(w))]
    return angle * axis / norm
