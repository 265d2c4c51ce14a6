"""The capability map (Zacharias et al.): where the hand can be, and pointing which way.

Voxels over the workspace × approach directions (the hand's +z) × rolls about them, each cell
true when the arm reaches that hand pose without hitting itself. Built offline by IK sampling
(`build`, parallel over local processes or a Ray cluster), saved as a small `.npz` keyed by a
hash of the robot model, loaded in milliseconds. `approaches(position)` ranks the directions
the hand can take at a point — what the grasp planner tries first.
"""

from __future__ import annotations

import hashlib
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from nlmanip.atomic import write_atomic
from nlmanip.geometry import sphere_directions

Array = NDArray[np.float64]
#: The coarse map shipped in objectdb/robots and rebuilt by `make setup` when missing [m].
COARSE_RESOLUTION_M = 0.1
WORKSPACE_MIN = (0.1, -0.8, -0.05)
WORKSPACE_MAX = (1.0, 0.8, 0.65)
DIRECTIONS = 26
ROLLS = 4
#: A looser IK tolerance than planning's: the map ranks, accurate IK decides later.
MAP_POSITION_TOLERANCE_M = 0.01


@dataclass(frozen=True)
class CapabilityMap:
    """`reach[i, j, k, d]`: bit r set when roll r of direction d is reachable at voxel (i, j, k)
    whose centre is `origin + (i, j, k) · resolution`; `directions` (D, 3) in the world frame."""

    robot_hash: str
    origin: Array
    resolution_m: float
    directions: Array
    rolls: int
    reach: NDArray[np.uint8]
    build_s: float = 0.0

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(self.reach.shape[:3])

    def voxel(self, position: Iterable[float]) -> tuple[int, int, int] | None:
        idx = np.round((np.asarray(list(position), float) - self.origin) / self.resolution_m)
        i = idx.astype(int)
        if np.any(i < 0) or np.any(i >= np.array(self.shape)):
            return None
        return int(i[0]), int(i[1]), int(i[2])

    def approaches(self, position: Iterable[float], minimum_rolls: int = 1) -> Array:
        """Directions (K, 3, world frame) the hand can approach `position` along, best first
        (most reachable rolls, then nearby voxels agreeing); empty outside the map."""
        v = self.voxel(position)
        if v is None:
            return np.zeros((0, 3))
        counts = _popcount(self.reach[v]).astype(float)
        neighbourhood = self.reach[
            max(v[0] - 1, 0) : v[0] + 2, max(v[1] - 1, 0) : v[1] + 2, max(v[2] - 1, 0) : v[2] + 2
        ]
        support = _popcount(neighbourhood).reshape(-1, len(self.directions)).mean(axis=0)
        keep = np.flatnonzero(counts >= minimum_rolls)
        order = keep[np.lexsort((-support[keep], -counts[keep]))]
        return self.directions[order]

    def reachability(self) -> float:
        """Share of voxels where at least one approach is reachable."""
        return float(np.mean(self.reach.reshape(*self.shape, -1).any(axis=3)))

    def save(self, path: Path) -> None:
        import io

        buffer = io.BytesIO()
        np.savez_compressed(
            buffer,
            robot_hash=np.array(self.robot_hash),
            origin=self.origin,
            resolution_m=np.array(self.resolution_m),
            directions=self.directions,
            rolls=np.array(self.rolls),
            reach=self.reach,
            build_s=np.array(self.build_s),
        )
        path.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(path, buffer.getvalue())

    @classmethod
    def load(cls, path: Path) -> CapabilityMap:
        with np.load(path) as data:
            return cls(
                str(data["robot_hash"]),
                data["origin"],
                float(data["resolution_m"]),
                data["directions"],
                int(data["rolls"]),
                data["reach"],
                float(data["build_s"]),
            )


def robot_hash(model_text: str) -> str:
    return hashlib.sha256(model_text.encode()).hexdigest()[:16]


def map_filename(hand: str, digest: str, resolution_m: float) -> str:
    return f"capability_{hand}_{digest}_{round(resolution_m * 1000)}mm.npz"


def grid(resolution_m: float) -> tuple[Array, tuple[int, int, int]]:
    lo, hi = np.array(WORKSPACE_MIN), np.array(WORKSPACE_MAX)
    shape = np.floor((hi - lo) / resolution_m).astype(int) + 1
    return lo, (int(shape[0]), int(shape[1]), int(shape[2]))


def build(
    digest: str,
    resolution_m: float,
    reach_slab: Callable[[list[int], Array, float, Array, int], NDArray[np.uint8]],
    workers: int,
    map_executor: Callable[..., list[NDArray[np.uint8]]],
) -> CapabilityMap:
    """Fill the map slab by slab (one x index each): `map_executor(reach_slab, tasks, workers)`
    runs `reach_slab(xs, origin, resolution, directions, rolls)` over the slabs."""
    start = time.perf_counter()
    origin, shape = grid(resolution_m)
    directions = sphere_directions(DIRECTIONS)
    chunks = [list(c) for c in np.array_split(np.arange(shape[0]), max(1, shape[0]))]
    tasks = [(c, origin, resolution_m, directions, ROLLS) for c in chunks]
    slabs = map_executor(reach_slab, tasks, workers)
    reach = np.concatenate(slabs, axis=0)
    return CapabilityMap(
        digest, origin, resolution_m, directions, ROLLS, reach, time.perf_counter() - start
    )


def _popcount(bits: NDArray[np.uint8]) -> NDArray[np.int64]:
    return np.unpackbits(bits[..., None], axis=-1).sum(axis=-1).astype(np.int64)
