"""The other batches on a real local Ray: capability-map slabs and corpus scoring give what
the local executor gives, bit for bit, and leave no Ray process behind."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from functools import partial
from pathlib import Path

import numpy as np
import pytest
from nlmanip_motion_ompl import capability
from nlmanip_motion_ompl.capability import CapabilityMap, grid
from nlmanip_motion_ompl.capability_build import reach_slab, run_local, run_ray
from ray_processes import RAY_PROCESSES, left_running, processes

from nlmanip.geometry import sphere_directions

EVAL = Path(__file__).resolve().parents[1] / "data" / "eval"
NLMANIP = [sys.executable, "-m", "nlmanip"]


def _slabs(resolution_m: float, count: int) -> list[tuple[object, ...]]:
    origin, shape = grid(resolution_m)
    directions = sphere_directions(capability.DIRECTIONS)
    xs = np.linspace(0, shape[0] - 1, count).astype(int)
    return [([int(x)], origin, resolution_m, directions, capability.ROLLS) for x in xs]


@pytest.mark.slow
def test_capability_slabs_on_ray_are_the_local_slabs() -> None:
    before = set(processes(*RAY_PROCESSES))
    tasks = _slabs(0.3, 2)
    work = partial(reach_slab, hand="dlr_hit_ii")
    local = run_local(work, tasks, 1)
    remote = run_ray(work, tasks, 2)
    assert len(remote) == len(local) == 2
    assert all(np.array_equal(a, b) for a, b in zip(local, remote, strict=True))
    assert any(a.any() for a in local)  # the arm reaches somewhere: not a trivially empty map
    assert not left_running(set(processes(*RAY_PROCESSES)) - before)


def test_a_map_saved_twice_at_different_times_is_the_same_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    rng = np.random.default_rng(0)
    reach = rng.integers(0, 16, (2, 3, 4, 26), dtype=np.uint8)
    made = CapabilityMap("abc", np.zeros(3), 0.1, sphere_directions(26), 4, reach, build_s=3.5)
    made.save(tmp_path / "a.npz")
    monkeypatch.setattr(time, "time", lambda: 2_000_000_000.0)  # what numpy stamps a member with
    CapabilityMap(
        *[getattr(made, f) for f in ("robot_hash", "origin", "resolution_m")],
        made.directions,
        4,
        reach,
        build_s=99.0,
    ).save(tmp_path / "b.npz")
    assert (tmp_path / "a.npz").read_bytes() == (tmp_path / "b.npz").read_bytes()
    loaded = CapabilityMap.load(tmp_path / "a.npz")
    assert np.array_equal(loaded.reach, reach) and loaded.build_s == 3.5  # from its record


@pytest.mark.slow
def test_a_corpus_scored_on_ray_scores_as_it_does_locally() -> None:
    before = set(processes(*RAY_PROCESSES))
    corpus = str(EVAL / "paper_instructions.jsonl")
    outputs = []
    for extra in ([], ["--executor", "ray", "--workers", "2"]):
        out = subprocess.run(
            [*NLMANIP, "eval", "parse", corpus, "--json", "--misses", *extra],
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert out.returncode == 0, out.stderr
        outputs.append(json.loads(out.stdout))
    assert outputs[0] == outputs[1]
    assert outputs[0]["all"]["records"] > 0
    assert not left_running(set(processes(*RAY_PROCESSES)) - before)


def test_eval_on_ray_refuses_workers_without_ray() -> None:
    corpus = str(EVAL / "paper_instructions.jsonl")
    out = subprocess.run(
        [*NLMANIP, "eval", "parse", corpus, "--workers", "2"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 2 and "--executor ray" in out.stderr


@pytest.mark.parametrize("workers", ["0", "-3"])
def test_eval_on_ray_refuses_fewer_than_one_worker(workers: str) -> None:
    corpus = str(EVAL / "paper_instructions.jsonl")
    out = subprocess.run(
        [*NLMANIP, "eval", "parse", corpus, "--executor", "ray", "--workers", workers],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 2, out.stderr
    assert f"--workers must be at least 1, not {workers}" in out.stderr
    assert "Traceback" not in out.stderr


@pytest.mark.slow
def test_the_language_batch_on_ray_says_how_many_workers_parsed_it() -> None:
    out = subprocess.run(
        [*NLMANIP, "bench", "--stages", "language", "--executor", "ray", "--workers", "2"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("nlmanip bench: seed 0, executor ray (2 workers)"), out.stdout
    assert "language" in out.stdout and "runs" in out.stdout
