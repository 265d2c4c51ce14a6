"""Poses and rotations in the contract's conventions: metres, radians, quaternions (x, y, z, w).

A `Pose` is always of an object's own frame (that of its mesh and `cloud.ply`) in the world
frame, z up (`CONTRACT.md`, Frames and units).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


def quaternion_from_yaw(yaw_rad: float) -> tuple[float, float, float, float]:
    return (0.0, 0.0, math.sin(yaw_rad / 2), math.cos(yaw_rad / 2))


def rotation_matrix(q_xyzw: tuple[float, float, float, float] | Array) -> Array:
    x, y, z, w = (float(v) for v in q_xyzw)
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if n == 0:
        raise ValueError("a zero quaternion is no rotation")
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def quaternion_from_matrix(r: Array) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a rotation matrix, w ≥ 0."""
    m = np.asarray(r, float)
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0:
        s = 2 * math.sqrt(trace + 1)
        q = ((m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, s / 4)
    else:
        i = int(np.argmax(np.diag(m)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2 * math.sqrt(1 + m[i, i] - m[j, j] - m[k, k])
        v = [0.0, 0.0, 0.0]
        v[i] = s / 4
        v[j] = (m[j, i] + m[i, j]) / s
        v[k] = (m[k, i] + m[i, k]) / s
        q = (v[0], v[1], v[2], (m[k, j] - m[j, k]) / s)
    sign = -1.0 if q[3] < 0 else 1.0
    return (sign * q[0], sign * q[1], sign * q[2], sign * q[3])


def sphere_directions(n: int) -> Array:
    """`n` unit vectors spread evenly over the sphere (a Fibonacci lattice), (n, 3)."""
    k = np.arange(n) + 0.5
    phi = np.arccos(1 - 2 * k / n)
    theta = np.pi * (1 + 5**0.5) * k
    return np.stack([np.cos(theta) * np.sin(phi), np.sin(theta) * np.sin(phi), np.cos(phi)], 1)


def frame_along(z_axis: Array, roll_rad: float) -> Array:
    """A rotation (columns: the frame's axes) whose +z is `z_axis`, rolled by `roll_rad`
    about it — a hand approaching along `z_axis`."""
    z = np.asarray(z_axis, float) / np.linalg.norm(z_axis)
    helper = np.array([0.0, 0.0, 1.0]) if abs(z[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    c, s = np.cos(roll_rad), np.sin(roll_rad)
    return np.stack([c * x + s * y, -s * x + c * y, z], axis=1)


@dataclass(frozen=True)
class Pose:
    """The pose of a frame in the world: `position` [m] and unit quaternion (x, y, z, w)."""

    position: tuple[float, float, float]
    orientation: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)

    @classmethod
    def from_yaw(cls, x: float, y: float, z: float, yaw_rad: float = 0.0) -> Pose:
        return cls((float(x), float(y), float(z)), quaternion_from_yaw(yaw_rad))

    @classmethod
    def from_matrix(cls, transform: Array) -> Pose:
        t = np.asarray(transform, float)
        p = t[:3, 3]
        return cls((float(p[0]), float(p[1]), float(p[2])), quaternion_from_matrix(t[:3, :3]))

    @classmethod
    def from_json(cls, data: Any) -> Pose:
        """Parse `{"position": [x, y, z], "orientation": [qx, qy, qz, qw]}` (ValueError if not)."""
        if not isinstance(data, dict) or "position" not in data:
            raise ValueError('a pose is {"position": [x, y, z], "orientation": [qx, qy, qz, qw]}')
        position = data["position"]
        orientation = data.get("orientation", [0, 0, 0, 1])
        if not (isinstance(position, list | tuple) and len(position) == 3):
            raise ValueError("position must be three numbers [m]")
        if not (isinstance(orientation, list | tuple) and len(orientation) == 4):
            raise ValueError("orientation must be four numbers (qx, qy, qz, qw)")
        values = [*position, *orientation]
        if not all(isinstance(v, int | float) and not isinstance(v, bool) for v in values):
            raise ValueError("pose values must be numbers")
        if not all(math.isfinite(v) for v in values):
            raise ValueError("pose values must be finite")
        q = np.asarray(orientation, float)
        n = float(np.linalg.norm(q))
        if abs(n - 1) > 1e-3:
            raise ValueError(f"orientation must be a unit quaternion (its norm is {n:.4f})")
        qx, qy, qz, qw = (float(v) for v in q / n)
        return cls((float(position[0]), float(position[1]), float(position[2])), (qx, qy, qz, qw))

    def to_json(self) -> dict[str, list[float]]:
        return {
            "position": [round(v, 6) for v in self.position],
            "orientation": [round(v, 6) for v in self.orientation],
        }

    def matrix(self) -> Array:
        t = np.eye(4)
        t[:3, :3] = rotation_matrix(self.orientation)
        t[:3, 3] = self.position
        return t

    def compose(self, other: Pose) -> Pose:
        """`other` (given in this frame) in the world: this ∘ other."""
        return Pose.from_matrix(self.matrix() @ other.matrix())

    def inverse(self) -> Pose:
        """The world's frame seen from this one."""
        return Pose.from_matrix(np.asarray(np.linalg.inv(self.matrix()), float))

    def apply(self, points_local: Array) -> Array:
        """Points (N, 3) given in this frame, expressed in the world."""
        r = rotation_matrix(self.orientation)
        return np.asarray(points_local, float) @ r.T + np.asarray(self.position)

    @property
    def yaw_rad(self) -> float:
        r = rotation_matrix(self.orientation)
        return math.atan2(r[1, 0], r[0, 0])

    def is_upright(self, tolerance_rad: float = 0.2) -> bool:
        """Whether the frame's z axis points up within `tolerance_rad`."""
        z = rotation_matrix(self.orientation)[:, 2]
        return bool(z[2] >= math.cos(tolerance_rad))
