"""Filling the capability map: IK sampling of hand poses, one x-slab per task.

Each task builds its own robot world (no objects, the table out of the way: the map is the
robot's, not a scene's) through the configured simulator component, so it runs the same in
a local process pool or on Ray workers. `run_local` and `run_ray` are the two executors.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import partial
from typing import Any

import numpy as np
from numpy.typing import NDArray

from nlmanip.geometry import Pose, frame_along, quaternion_from_matrix
from nlmanip_motion_ompl.capability import MAP_POSITION_TOLERANCE_M

Array = NDArray[np.float64]
#: Beyond this distance from the shoulder no hand pose is reachable [m] (arm 0.855 + hand).
MAX_REACH_M = 1.15
SHOULDER = np.array([0.0, 0.0, 0.333])


def reach_slab(
    xs: list[int],
    origin: Array,
    resolution_m: float,
    directions: Array,
    rolls: int,
    hand: str = "dlr_hit_ii",
) -> NDArray[np.uint8]:
    """reach bits for voxels with x index in `xs`: (len(xs), ny, nz, directions)."""
    from nlmanip.pipeline import Pipeline
    from nlmanip_motion_ompl.capability import WORKSPACE_MAX

    pipe = Pipeline()
    world = pipe.empty_world(hand)
    try:
        shape = np.floor((np.array(WORKSPACE_MAX) - origin) / resolution_m).astype(int) + 1
        out = np.zeros((len(xs), shape[1], shape[2], len(directions)), np.uint8)
        rotations = [
            [frame_along(d, 2 * np.pi * r / rolls) for r in range(rolls)] for d in directions
        ]
        for a, i in enumerate(xs):
            seed: Array | None = None
            for j in range(shape[1]):
                for k in range(shape[2]):
                    p = origin + resolution_m * np.array([i, j, k])
                    if np.linalg.norm(p - SHOULDER) > MAX_REACH_M:
                        continue
                    for d, rolled in enumerate(rotations):
                        bits = 0
                        for r, rot in enumerate(rolled):
                            pose = Pose((p[0], p[1], p[2]), quaternion_from_matrix(rot))
                            q = world.inverse(
                                pose, seed, MAP_POSITION_TOLERANCE_M, 0.05, quick=True
                            )
                            if q is not None and world.is_valid(q):
                                bits |= 1 << r
                                seed = q
                        out[a, j, k, d] = bits
        return out
    finally:
        world.close()


def run_local(
    work: Callable[..., NDArray[np.uint8]], tasks: list[tuple[Any, ...]], workers: int
) -> list[NDArray[np.uint8]]:
    """Run the slabs in a pool of `workers` local processes (spawned: no inherited clients)."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    if workers <= 1:
        return [work(*t) for t in tasks]
    context = multiprocessing.get_context("spawn")
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=context)
    try:
        return list(pool.map(_star, [partial(work, *t) for t in tasks]))
    except BaseException:
        # interrupted or terminated: the workers would otherwise finish their slabs (minutes)
        # for nobody, or outlive us
        for process in list(getattr(pool, "_processes", {}).values()):
            process.terminate()
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def run_ray(
    work: Callable[..., NDArray[np.uint8]],
    tasks: list[tuple[Any, ...]],
    workers: int,
    address: str | None = None,
) -> list[NDArray[np.uint8]]:
    """Run the slabs as Ray tasks: on the cluster at `address` (or `RAY_ADDRESS`), else on a
    local Ray of `workers` CPUs on loopback. Results come back in task order, so the map is
    the same as a local build's, byte for byte."""
    from nlmanip.ray_cluster import RayCluster

    with RayCluster(address, cpus=workers) as cluster:
        remote = cluster.ray.remote(_apply)  # Ray takes functions, not partials
        return list(cluster.ray.get([remote.remote(work, *t) for t in tasks]))


def _apply(work: Callable[..., NDArray[np.uint8]], *args: Any) -> NDArray[np.uint8]:
    return work(*args)


def _star(job: Callable[[], NDArray[np.uint8]]) -> NDArray[np.uint8]:
    return job()
