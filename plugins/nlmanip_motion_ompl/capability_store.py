"""Where capability maps live: the user's cache (finer builds) first, then the coarse map the
project ships in `objectdb/robots/`. Files are named by hand, robot-model hash and resolution,
so a changed hand or arm never picks up a stale map."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from nlmanip.pipeline import Pipeline
from nlmanip_motion_ompl.capability import (
    COARSE_RESOLUTION_M,
    CapabilityMap,
    build,
    map_filename,
)


def folders(pipe: Pipeline) -> list[Path]:
    return [pipe.settings.paths.cache / "capability", pipe.settings.paths.objectdb / "robots"]


def robot_digest(pipe: Pipeline, hand: str) -> str:
    world = pipe.empty_world(hand)
    try:
        return world.robot_hash
    finally:
        world.close()


def load_capability_map(
    pipe: Pipeline, hand: str, digest: str | None = None
) -> CapabilityMap | None:
    """The finest map for `hand` on this robot model, or None."""
    digest = digest or robot_digest(pipe, hand)
    found = []
    for folder in folders(pipe):
        found += sorted(folder.glob(map_filename(hand, digest, 0).replace("_0mm", "_*mm")))
    if not found:
        return None
    maps = [CapabilityMap.load(p) for p in found]
    return min(maps, key=lambda m: m.resolution_m)


def build_capability_map(
    pipe: Pipeline,
    hand: str,
    resolution_m: float = COARSE_RESOLUTION_M,
    workers: int = 2,
    executor: str = "local",
    address: str | None = None,
    output: Path | None = None,
) -> tuple[CapabilityMap, Path]:
    from functools import partial

    from nlmanip_motion_ompl.capability_build import reach_slab, run_local, run_ray

    digest = robot_digest(pipe, hand)
    work = partial(reach_slab, hand=hand)
    run: Callable[..., list[NDArray[np.uint8]]] = (
        partial(run_ray, address=address) if executor == "ray" else run_local
    )
    capability = build(digest, resolution_m, work, workers, run)
    folder = output or folders(pipe)[0]
    path = folder / map_filename(hand, digest, resolution_m)
    capability.save(path)
    return capability, path
