"""The shipped capability map: it fits this robot, loads fast, and proposes sensible approaches."""

from __future__ import annotations

import json
import subprocess
import sys
import time

import numpy as np
from nlmanip_motion_ompl.capability_store import load_capability_map

from nlmanip.pipeline import Pipeline


def test_the_shipped_map_matches_the_robot_and_loads_in_milliseconds(pipeline: Pipeline) -> None:
    world = pipeline.empty_world()
    digest = world.robot_hash
    world.close()
    start = time.perf_counter()
    capability = load_capability_map(pipeline, "dlr_hit_ii", digest)
    elapsed = time.perf_counter() - start
    assert capability is not None, "run `nlmanip capmap build`"
    assert capability.robot_hash == digest
    assert elapsed < 0.5
    assert 0.4 < capability.reachability() < 0.95


def test_approaches_over_the_table_include_top_down_and_none_far_away(pipeline: Pipeline) -> None:
    capability = load_capability_map(pipeline, "dlr_hit_ii")
    assert capability is not None
    near = capability.approaches((0.5, 0.0, 0.15))
    assert len(near) >= 8
    assert any(d[2] < -0.8 for d in near), "a top-down approach should be reachable there"
    assert len(capability.approaches((1.0, 0.8, 0.6))) == 0  # 1.3 m from the shoulder
    assert len(capability.approaches((5.0, 0.0, 0.0))) == 0  # outside the map


def test_the_map_agrees_with_accurate_ik(pipeline: Pipeline) -> None:

    from nlmanip.geometry import Pose, frame_along, quaternion_from_matrix

    capability = load_capability_map(pipeline, "dlr_hit_ii")
    assert capability is not None
    world = pipeline.empty_world()
    try:
        agree = 0
        cells = [(0.5, 0.0, 0.15), (0.4, 0.3, 0.25), (0.7, -0.2, 0.05)]
        for p in cells:
            v = capability.voxel(p)
            assert v is not None
            centre = capability.origin + capability.resolution_m * np.array(v)
            for d, bits in zip(capability.directions, capability.reach[v], strict=True):
                pose = Pose(tuple(centre), quaternion_from_matrix(frame_along(d, 0.0)))
                q = world.inverse(pose)
                reachable = q is not None and world.is_valid(q)
                agree += reachable == bool(bits & 1)
        assert agree / (len(cells) * len(capability.directions)) > 0.8
    finally:
        world.close()


def test_capmap_show_reports_resolution_and_the_hash_load_and_query_times_apart() -> None:
    out = subprocess.run(
        [sys.executable, "-m", "nlmanip", "capmap", "show", "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    assert report["hand"] == "dlr_hit_ii" and report["resolution_m"] == 0.1
    assert report["build_s"] > 0
    for key in ("robot_hash_s", "load_s", "query_ms"):
        assert isinstance(report[key], float) and report[key] >= 0, key


def test_a_terminated_local_build_leaves_no_pool_worker() -> None:
    """`kill` on `capmap build --workers 2`: exit 143 at once, and the spawned workers go too
    (before, they went on computing their slabs for nobody)."""
    import signal
    import time
    from pathlib import Path

    command = [sys.executable, "-m", "nlmanip", "capmap", "build", "--resolution", "0.05"]
    build = subprocess.Popen([*command, "--workers", "2", "--output", "/nonexistent-never-written"])
    try:
        deadline = time.monotonic() + 120
        while len(_children(build.pid)) < 2 and time.monotonic() < deadline:
            time.sleep(0.5)
        workers = _children(build.pid)
        assert len(workers) >= 2, "the pool never started"
        time.sleep(3)  # the workers are into their first slabs
        build.send_signal(signal.SIGTERM)
        assert build.wait(timeout=60) == 143
    finally:
        if build.poll() is None:
            build.kill()
    deadline = time.monotonic() + 20
    while any(Path(f"/proc/{p}").exists() for p in workers) and time.monotonic() < deadline:
        time.sleep(0.5)
    assert not [p for p in workers if Path(f"/proc/{p}").exists()]


def _children(pid: int) -> list[int]:
    from pathlib import Path

    found = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            found.append(int(stat.parent.name))
    return found
