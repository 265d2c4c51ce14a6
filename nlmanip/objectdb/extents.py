"""What the spatial stage needs to know of an object's shape, read off its cloud once.

Extents in the object frame, the surface others are put *on* (the largest horizontal upward-
facing patch: a tray's floor, not its rim) and whether that surface lies in a cavity (a mug's
bottom: "inside of").
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from nlmanip.objectdb.ply import read_ply

#: A point faces up when its normal's z exceeds this.
_UP = 0.9
_BIN_M = 0.004
#: A support patch this far below the object's top is a cavity floor [m].
_CAVITY_DEPTH_M = 0.02


@dataclass(frozen=True)
class ObjectExtent:
    """Shape summary in the object frame [m].

    `support_z` is the height of the patch objects rest on, `support_min_xy` / `support_max_xy`
    its extent; `cavity` tells that the patch is the floor of a cavity (contents go *inside*).
    `radius_xy` is the largest horizontal distance of the surface from the object's z axis.
    """

    aabb_min: tuple[float, float, float]
    aabb_max: tuple[float, float, float]
    support_z: float
    support_min_xy: tuple[float, float]
    support_max_xy: tuple[float, float]
    cavity: bool
    radius_xy: float

    @property
    def height(self) -> float:
        return self.aabb_max[2] - self.aabb_min[2]

    @property
    def half_size_xy(self) -> tuple[float, float]:
        return (
            (self.aabb_max[0] - self.aabb_min[0]) / 2,
            (self.aabb_max[1] - self.aabb_min[1]) / 2,
        )

    @property
    def center_xy(self) -> tuple[float, float]:
        return (
            (self.aabb_max[0] + self.aabb_min[0]) / 2,
            (self.aabb_max[1] + self.aabb_min[1]) / 2,
        )


def extent_of_cloud(points: np.ndarray, normals: np.ndarray) -> ObjectExtent:
    lo, hi = points.min(axis=0), points.max(axis=0)
    up = normals[:, 2] > _UP
    if up.any():
        z = points[up, 2]
        bins = np.round(z / _BIN_M).astype(int)
        values, counts = np.unique(bins, return_counts=True)
        level = values[np.argmax(counts)] * _BIN_M
        patch = points[up][np.abs(z - level) <= _BIN_M]
        support_z = float(patch[:, 2].mean())
        pmin, pmax = patch[:, :2].min(axis=0), patch[:, :2].max(axis=0)
    else:
        support_z, pmin, pmax = float(hi[2]), lo[:2], hi[:2]
    radius = float(np.max(np.linalg.norm(points[:, :2], axis=1)))
    return ObjectExtent(
        aabb_min=(float(lo[0]), float(lo[1]), float(lo[2])),
        aabb_max=(float(hi[0]), float(hi[1]), float(hi[2])),
        support_z=support_z,
        support_min_xy=(float(pmin[0]), float(pmin[1])),
        support_max_xy=(float(pmax[0]), float(pmax[1])),
        cavity=bool(hi[2] - support_z > _CAVITY_DEPTH_M),
        radius_xy=radius,
    )


@lru_cache(maxsize=256)
def _cached(path: str, mtime_ns: int) -> ObjectExtent:
    cloud = read_ply(Path(path))
    return extent_of_cloud(cloud.points_object, cloud.normals_object)


def extent_of(cloud_path: Path) -> ObjectExtent:
    """The extent of the object whose cloud is `cloud_path` (cached until the file changes)."""
    return _cached(str(cloud_path), cloud_path.stat().st_mtime_ns)
