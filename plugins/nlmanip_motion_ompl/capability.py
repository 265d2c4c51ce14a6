"""The capability map (Zacharias et al.): where the hand can be, and pointing which way.

Voxels over the workspace × approach directions (the hand's +z) × rolls about them, each cell
true when the arm reaches that hand pose without hitting itself. Built offline by IK sampling
(`build`, parallel over local processes or a Ray cluster), saved as a small `.npz` keyed by a
hash of the robot model, loaded in milliseconds. `approaches(position)` ranks the directions
the hand can take at a point — what the grasp planner tries first.
"""

from __future__ import annotations

import hashlib
import io
import json
import time
import zipfile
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
        """The map as `.npz`, the same bytes for the same map however it was built (local or
        Ray, any number of workers, any day); how long the build took goes beside it, in
        `<name>.build.json`, as it is a fact of the build, not of the map."""
        arrays = {
            "robot_hash": np.array(self.robot_hash),
            "origin": self.origin,
            "resolution_m": np.array(self.resolution_m),
            "directions": self.directions,
            "rolls": np.array(self.rolls),
            "reach": self.reach,
        }
        path.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(path, _npz_bytes(arrays))
        write_atomic(_build_record(path), json.dumps({"build_s": self.build_s}).encode())

    @classmethod
    def load(cls, path: Path) -> CapabilityMap:
        with np.load(path) as data:
            # maps saved before the build record kept their build time inside
            build_s = float(data["build_s"]) if "build_s" in data else _build_s(path)
            return cls(
                str(data["robot_hash"]),
                data["origin"],
                float(data["resolution_m"]),
                data["directions"],
                int(data["rolls"]),
                data["reach"],
                build_s,
            )


def _npz_bytes(arrays: dict[str, NDArray[np.generic]]) -> bytes:
    """What `np.savez_compressed` writes, minus its one varying part: each member's
    modification time, which numpy sets to now."""
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as archive:
        for name, array in arrays.items():
            member = io.BytesIO()
            np.lib.format.write_array(member, np.asanyarray(array), allow_pickle=False)
            info = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            archive.writestr(info, member.getvalue())
    return buffer.getvalue()


def _build_record(path: Path) -> Path:
    return path.with_name(path.name.removesuffix(".npz") + ".build.json")


def _build_s(path: Path) -> float:
    try:
        return float(json.loads(_build_record(path).read_text())["build_s"])
    except (OSError, ValueError, KeyError, TypeError):
        return 0.0  # a map copied without its record: the map itself is whole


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
