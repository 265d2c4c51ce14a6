"""Seeded random tabletop layouts: the scene's objects re-placed at random stable poses.

Each object keeps its resting orientation and height from the scene file (so it stays stable)
and gets a random yaw about the vertical and a random place: the centroid of its points inside
the arm's reach box, its whole footprint on the table, and at least `margin_m` from every
other footprint. A layout is a function of (seed, index) alone, so layout 17 of seed 0 is the
same scene whichever other layouts are generated, in whatever order.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Self

import numpy as np
from numpy.typing import NDArray

from nlmanip.errors import NlmanipError
from nlmanip.geometry import Pose, quaternion_from_matrix, rotation_matrix
from nlmanip.objectdb.ply import read_ply
from nlmanip.scene import Scene, SceneObject

Array = NDArray[np.float64]


class LayoutError(NlmanipError):
    """The objects do not fit the reach box and table with the margin asked for."""


@dataclass(frozen=True)
class ReachBox:
    """Where object centroids may go [m, world frame]: in front of the robot, in reach."""

    x_min_m: float = 0.35
    x_max_m: float = 0.75
    y_abs_max_m: float = 0.35


@dataclass(frozen=True)
class Footprint:
    """An object's outline on the table: the x-y bounding box [m] of its cloud in its resting
    orientation, about the object's origin (yaw not yet applied), and the cloud's centroid."""

    x_min_m: float
    x_max_m: float
    y_min_m: float
    y_max_m: float
    centroid_m: tuple[float, float] = (0.0, 0.0)

    @classmethod
    def of(cls, obj: SceneObject) -> Footprint:
        points = read_ply(obj.entry.require_cloud()).points_object
        resting = np.asarray(points, float) @ rotation_matrix(obj.pose.orientation).T
        low, high = resting[:, :2].min(axis=0), resting[:, :2].max(axis=0)
        mean = resting[:, :2].mean(axis=0)
        return cls(
            float(low[0]), float(high[0]), float(low[1]), float(high[1]),
            (float(mean[0]), float(mean[1])),
        )  # fmt: skip

    @property
    def area_m2(self) -> float:
        return (self.x_max_m - self.x_min_m) * (self.y_max_m - self.y_min_m)

    def corners(self, x_m: float, y_m: float, yaw_rad: float) -> Array:
        """The four corners (4, 2) in the world with the object's origin at (x, y), yawed."""
        box = np.array(
            [
                [self.x_min_m, self.y_min_m],
                [self.x_max_m, self.y_min_m],
                [self.x_max_m, self.y_max_m],
                [self.x_min_m, self.y_max_m],
            ]
        )
        c, s = math.cos(yaw_rad), math.sin(yaw_rad)
        return box @ np.array([[c, s], [-s, c]]) + np.array([x_m, y_m])


def separated(a: Array, b: Array, margin_m: float) -> bool:
    """Whether two convex polygons (N, 2) are at least `margin_m` apart along some edge
    normal — a gap there bounds their true distance from below, so this never passes an
    overlap."""
    for polygon in (a, b):
        edges = np.roll(polygon, -1, axis=0) - polygon
        normals = np.stack([-edges[:, 1], edges[:, 0]], axis=1)
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        for n in normals:
            pa, pb = a @ n, b @ n
            if pb.min() - pa.max() >= margin_m or pa.min() - pb.max() >= margin_m:
                return True
    return False


@dataclass(frozen=True)
class LayoutGenerator:
    """Random layouts of `base`'s objects; `footprints` in the order of `base.objects`."""

    base: Scene
    footprints: tuple[Footprint, ...]
    reach: ReachBox = ReachBox()
    margin_m: float = 0.04
    table_margin_m: float = 0.02
    tries_per_object: int = 200
    restarts: int = 100

    @classmethod
    def of(cls, base: Scene, reach: ReachBox | None = None, margin_m: float = 0.04) -> Self:
        return cls(base, tuple(Footprint.of(o) for o in base), reach or ReachBox(), margin_m)

    def layout(self, seed: int, index: int) -> Scene:
        """Layout `index` of `seed`: the base scene with every object re-placed."""
        if seed < 0 or index < 0:
            raise LayoutError(f"seed and index are non-negative, not {seed} and {index}")
        rng = np.random.default_rng([seed, index])
        # the biggest first: small objects fit in the gaps big ones leave, not the reverse
        order = sorted(range(len(self.footprints)), key=lambda i: -self.footprints[i].area_m2)
        for _ in range(self.restarts):
            poses = self._try(rng, order)
            if poses is not None:
                objects = tuple(replace(o, pose=poses[i]) for i, o in enumerate(self.base.objects))
                return replace(self.base, name=f"{self.base.name}-{seed}-{index}", objects=objects)
        raise LayoutError(
            f"no layout of {len(self.footprints)} objects {self.margin_m} m apart fits the "
            f"reach box after {self.restarts} attempts; lower the margin or use fewer objects"
        )

    def layouts(self, seed: int, count: int) -> list[Scene]:
        return [self.layout(seed, i) for i in range(count)]

    def _try(self, rng: np.random.Generator, order: Sequence[int]) -> dict[int, Pose] | None:
        placed: list[Array] = []
        poses: dict[int, Pose] = {}
        for i in order:
            pose, corners = self._place(rng, i, placed)
            if pose is None or corners is None:
                return None
            placed.append(corners)
            poses[i] = pose
        return poses

    def _place(
        self, rng: np.random.Generator, i: int, placed: list[Array]
    ) -> tuple[Pose | None, Array | None]:
        footprint, original = self.footprints[i], self.base.objects[i].pose
        cx, cy = footprint.centroid_m
        r = self.reach
        for _ in range(self.tries_per_object):
            yaw = float(rng.uniform(-math.pi, math.pi))
            x = float(rng.uniform(r.x_min_m, r.x_max_m))
            y = float(rng.uniform(-r.y_abs_max_m, r.y_abs_max_m))
            # (x, y) is where the centroid goes; the origin sits offset from it
            c, s = math.cos(yaw), math.sin(yaw)
            ox, oy = x - (c * cx - s * cy), y - (s * cx + c * cy)
            corners = footprint.corners(ox, oy, yaw)
            on_table = all(
                self.base.table.contains_xy(float(px), float(py), self.table_margin_m)
                for px, py in corners
            )
            if on_table and all(separated(corners, other, self.margin_m) for other in placed):
                return _yawed(original, ox, oy, yaw), corners
        return None, None


def _yawed(resting: Pose, x_m: float, y_m: float, yaw_rad: float) -> Pose:
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    yaw = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    orientation = quaternion_from_matrix(yaw @ rotation_matrix(resting.orientation))
    return Pose((x_m, y_m, resting.position[2]), orientation)
