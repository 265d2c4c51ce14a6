"""`nlmanip capmap build [--hand H] [--resolution M] [--workers N] [--executor local|ray]`.

Builds the arm's capability map for a hand (the motion planner's approach directions). The
coarse 10 cm map ships in `objectdb/robots/`; finer ones (published builds use 5 cm, about an
hour on one machine) go to the cache, spread over local processes or a Ray cluster
(`--executor ray --address HOST:PORT`; without an address a local Ray on loopback only).
`nlmanip capmap show [--json]` reports the map a planner would use: resolution, build time,
and apart the time to hash the robot model, to load the file and to answer one query.
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
from typing import Any


def register(sub: Any) -> None:
    p = sub.add_parser("capmap", help="build or inspect the arm's capability map")
    actions = p.add_subparsers(dest="action", metavar="ACTION", required=True)
    b = actions.add_parser("build", help="fill a capability map by IK sampling")
    b.add_argument("--hand", default=None, help="hand component (default from settings)")
    b.add_argument("--resolution", type=float, default=0.1, help="voxel size [m] (default 0.1)")
    b.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    b.add_argument("--executor", choices=("local", "ray"), default="local")
    b.add_argument("--address", default=None, help="a Ray cluster to join (ray executor)")
    b.add_argument("--output", type=Path, default=None, help="folder (default: the cache)")
    b.add_argument("--json", action="store_true")
    b.set_defaults(run=run_build)
    s = actions.add_parser("show", help="what map the planner would use")
    s.add_argument("--hand", default=None)
    s.add_argument("--json", action="store_true")
    s.set_defaults(run=run_show)


def _plugin() -> Any:
    try:
        import nlmanip_motion_ompl.capability_store as store
    except ImportError:
        from nlmanip.errors import ResourceMissing

        raise ResourceMissing(
            "capability maps come with the nlmanip_motion_ompl plugin, which is not installed"
        ) from None
    return store


def run_build(args: argparse.Namespace) -> int:
    from nlmanip.errors import ConfigError
    from nlmanip.pipeline import Pipeline

    if not 0.02 <= args.resolution <= 0.3:
        raise ConfigError("--resolution must be between 0.02 and 0.3 m (coarse: 0.1, fine: 0.05)")
    pipe = Pipeline()
    hand = args.hand or pipe.settings.component("hand")
    pipe.hand(hand)  # unknown hands fail here, listing the known ones
    capability, path = _plugin().build_capability_map(
        pipe, hand, args.resolution, max(1, args.workers), args.executor, args.address, args.output
    )
    report = {
        "hand": hand,
        "path": str(path),
        "resolution_m": capability.resolution_m,
        "voxels": int(
            capability.reach.shape[0] * capability.reach.shape[1] * capability.reach.shape[2]
        ),
        "directions": len(capability.directions),
        "rolls": capability.rolls,
        "reachable_share": round(capability.reachability(), 4),
        "build_s": round(capability.build_s, 1),
    }
    print(json.dumps(report) if args.json else "\n".join(f"{k}: {v}" for k, v in report.items()))
    return 0


def run_show(args: argparse.Namespace) -> int:
    import time

    from nlmanip.pipeline import Pipeline

    pipe = Pipeline()
    hand = args.hand or pipe.settings.component("hand")
    store = _plugin()
    # the file is found by the robot model's hash, which needs the model built: timed apart,
    # since a planner's worker hashes once and then only loads
    start = time.perf_counter()
    digest = store.robot_digest(pipe, hand)
    hashed = time.perf_counter()
    capability = store.load_capability_map(pipe, hand, digest)
    loaded = time.perf_counter()
    if capability is None:
        from nlmanip.errors import ResourceMissing

        raise ResourceMissing(
            f"no capability map for {hand}: run `nlmanip capmap build --hand {hand}`"
        )
    report = {
        "hand": hand,
        "resolution_m": capability.resolution_m,
        "shape": list(capability.shape),
        "reachable_share": round(capability.reachability(), 4),
        "build_s": round(capability.build_s, 1),
        "robot_hash_s": round(hashed - start, 4),
        "load_s": round(loaded - hashed, 4),
        "query_ms": round(1000 * _query_s(capability), 4),
    }
    print(json.dumps(report) if args.json else "\n".join(f"{k}: {v}" for k, v in report.items()))
    return 0


def _query_s(capability: Any, queries: int = 200) -> float:
    """Median time of one `approaches` query at points spread over the map's volume [s]."""
    import statistics
    import time

    import numpy as np

    rng = np.random.default_rng(0)
    low = np.asarray(capability.origin, float)
    high = low + capability.resolution_m * (np.asarray(capability.shape) - 1)
    times = []
    for point in rng.uniform(low, high, (queries, 3)):
        start = time.perf_counter()
        capability.approaches(point)
        times.append(time.perf_counter() - start)
    return statistics.median(times)
