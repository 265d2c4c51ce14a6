"""What the spatial stage needs to know of an object's shape, read off its cloud once.

Extents in the object frame, the surface others are put *on* (the largest horizontal upward-
facing patch: a tray's floor, not its rim), whether that surface lies in a cavity (a mug's
bottom: "inside of"), and the room *under* it where it stands on legs or panels (a shelf).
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
#: Less clear height than this over the middle of the footprint is no room under it [m].
_MIN_ROOM_M = 0.01
#: The span under an object between its legs grows outward from the middle in these steps [m].
_SPAN_STEP_M = 0.005


@dataclass(frozen=True)
class ObjectExtent:
    """Shape summary in the object frame [m].

    `support_z` is the height of the patch objects rest on, `support_min_xy` / `support_max_xy`
    its extent; `cavity` tells that the patch is the floor of a cavity (contents go *inside*).
    `radius_xy` is the largest horizontal distance of the surface from the object's z axis.
    `underside_z` is the lowest surface over the middle of the footprint where that is above
    the object's base (a shelf's board), else None: solid down to where it stands.
    `under_span_min_xy` / `under_span_max_xy` bound the room beneath it between its legs; a
    bound equal to the AABB's is open (nothing stands there: go in or stick out that way).
    """

    aabb_min: tuple[float, float, float]
    aabb_max: tuple[float, float, float]
    support_z: float
    support_min_xy: tuple[float, float]
    support_max_xy: tuple[float, float]
    cavity: bool
    radius_xy: float
    underside_z: float | None = None
    under_span_min_xy: tuple[float, float] | None = None
    under_span_max_xy: tuple[float, float] | None = None

    @property
    def clearance_z(self) -> float:
        """Height of the lowest surface over the middle of the footprint (object frame) [m]:
        the underside where there is room under the object, else its base."""
        return self.aabb_min[2] if self.underside_z is None else self.underside_z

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
    underside, span = _room_under(points, lo, hi)
    return ObjectExtent(
        aabb_min=(float(lo[0]), float(lo[1]), float(lo[2])),
        aabb_max=(float(hi[0]), float(hi[1]), float(hi[2])),
        support_z=support_z,
        support_min_xy=(float(pmin[0]), float(pmin[1])),
        support_max_xy=(float(pmax[0]), float(pmax[1])),
        cavity=bool(hi[2] - support_z > _CAVITY_DEPTH_M),
        radius_xy=radius,
        underside_z=underside,
        under_span_min_xy=None if span is None else span[0],
        under_span_max_xy=None if span is None else span[1],
    )


Span = tuple[tuple[float, float], tuple[float, float]]


def _room_under(
    points: np.ndarray, lo: np.ndarray, hi: np.ndarray
) -> tuple[float | None, Span | None]:
    """The underside over the middle half of the footprint and the leg-free span below it, or
    (None, None) for an object solid down to its base."""
    centre, half_size = (lo[:2] + hi[:2]) / 2, (hi[:2] - lo[:2]) / 2
    middle = np.all(np.abs(points[:, :2] - centre) <= half_size / 2, axis=1)
    if not middle.any():
        return None, None
    underside = float(points[middle, 2].min())
    if underside - lo[2] < _MIN_ROOM_M:
        return None, None
    legs = points[points[:, 2] < underside - _BIN_M, :2] - centre
    # grow a box from the middle, a step per side in turn, until a leg or the AABB stops it:
    # a shelf's panels stop it across, its open front and back only at the AABB
    half = np.zeros(2)
    growing = [True, True]
    while any(growing):
        for axis in (0, 1):
            if not growing[axis]:
                continue
            trial = half.copy()
            trial[axis] = min(half[axis] + _SPAN_STEP_M, half_size[axis])
            hit = bool(np.all(np.abs(legs) < trial, axis=1).any())
            if hit or trial[axis] == half[axis]:
                growing[axis] = False
            else:
                half = trial
    a, b = centre - half, centre + half
    return underside, ((float(a[0]), float(a[1])), (float(b[0]), float(b[1])))


@lru_cache(maxsize=256)
def _cached(path: str, mtime_ns: int) -> ObjectExtent:
    cloud = read_ply(Path(path))
    return extent_of_cloud(cloud.points_object, cloud.normals_object)


def table_extent(size_m: tuple[float, float, float]) -> ObjectExtent:
    """A table top as an extent: its frame at the middle of the top, the slab below it."""
    half = (size_m[0] / 2, size_m[1] / 2)
    return ObjectExtent(
        (-half[0], -half[1], -size_m[2]), (half[0], half[1], 0.0), 0.0,
        (-half[0], -half[1]), (half[0], half[1]), False, float(np.hypot(*half)),
    )  # fmt: skip


#: What the end states see of an object they know no shape of: its frame origin.
POINT = ObjectExtent((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.0, (0.0, 0.0), (0.0, 0.0), False, 0.0)


def extent_of(cloud_path: Path) -> ObjectExtent:
    """The extent of the object whose cloud is `cloud_path` (cached until the file changes)."""
    return _cached(str(cloud_path), cloud_path.stat().st_mtime_ns)
