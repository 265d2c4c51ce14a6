"""Memory stays flat in a long-lived process (the app runs for hours): 500 parse → ground →
grasp runs and 50 full plans (planned in the warm worker, executed in pybullet), with the
resident memory (`VmRSS`) of this process and of the worker checked after warm-up.

Slow (several minutes on two cores), so it is skipped unless asked for:

    NLMANIP_SOAK=1 .venv/bin/pytest -m soak tests/resources/test_memory_soak.py -s

`-s` shows the numbers measured.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator

import pytest
from proc_scan import rss_mb

from nlmanip.errors import NlmanipError
from nlmanip.pipeline import Pipeline

pytestmark = [
    pytest.mark.soak,
    pytest.mark.skipif(
        os.environ.get("NLMANIP_SOAK") != "1", reason="a soak test: set NLMANIP_SOAK=1"
    ),
]

#: `make bench` runs a short soak (NLMANIP_SOAK_RUNS=100, NLMANIP_SOAK_PLANS=16).
RUNS = int(os.environ.get("NLMANIP_SOAK_RUNS", "500"))
PLANS = int(os.environ.get("NLMANIP_SOAK_PLANS", "50"))
#: Runs before memory is first measured: caches (lexicon, clouds, hands' workspaces) fill.
WARM_UP_RUNS = min(50, RUNS // 5)
WARM_UP_PLANS = min(10, PLANS // 4)
#: Allowed resident growth after warm-up [MB] (allocator noise is a few MB).
GROWTH_MB = 30.0

#: Varied on purpose: every object, both tasks, relations, a relative clause and a seed per run,
#: so a cache keyed by request or by seed would show as growth.
INSTRUCTIONS = {
    "tabletop": (
        "take the spray",
        "put the mug on the plate",
        "put the drill to the right of the spray",
        "use the drill",
        "put the bottle in front of the tray",
        "pick up the mug that is behind the plate",
        "clean the table with the spray bottle",
        "put the bottle close to the mug",
    ),
    "kitchen": (
        "cut the bread with the knife",
        "stir with the spoon",
        "take the glass",
        "put the red mug next to the glass",
        "pick up the screwdriver",
    ),
}


def instructions() -> Iterator[tuple[str, str]]:
    while True:
        for scene, texts in INSTRUCTIONS.items():
            for text in texts:
                yield scene, text


def parse_ground_grasp(pipe: Pipeline, scene: str, text: str, seed: int) -> None:
    pipe.parse(text)
    ground = pipe.ground(text, scene, seed=seed)
    world = pipe.scene(scene)
    for clause, grounded in zip(ground.parse.clauses, ground.grounding, strict=True):
        if grounded is None or grounded.active is None:
            continue
        task = "pick" if clause.category == "pick_and_place" else "use"
        # no grasp for this seed is still a run, and still must not leak
        with contextlib.suppress(NlmanipError):
            pipe.plan_grasp(world.get(grounded.active).name, task, seed=seed)


def test_memory_stays_flat_over_500_grasp_runs_and_50_plans() -> None:
    pipe = Pipeline()
    try:
        runs = instructions()
        for i in range(RUNS):
            if i == WARM_UP_RUNS:
                after_warm_up = rss_mb()
            scene, text = next(runs)
            parse_ground_grasp(pipe, scene, text, seed=i)
        after_runs = rss_mb()
        print(
            f"\nparse-ground-grasp: RSS {after_warm_up:.1f} MB after run {WARM_UP_RUNS}, "
            f"{after_runs:.1f} MB after run {RUNS}"
        )

        executed = 0
        plans = instructions()
        for i in range(PLANS):
            if i == WARM_UP_PLANS:
                parent_before = rss_mb()
                worker_before = rss_mb(worker_pid(pipe))
            scene, text = next(plans)
            result = pipe.execute(text, scene, seed=i)
            executed += result.plan is not None
        worker_after = rss_mb(worker_pid(pipe))
        parent_after = rss_mb()
        print(
            f"plans ({executed}/{PLANS} planned): this process {parent_before:.1f} → "
            f"{parent_after:.1f} MB, worker {worker_before:.1f} → {worker_after:.1f} MB"
        )
    finally:
        pipe.close()
    assert after_runs - after_warm_up < GROWTH_MB
    assert parent_after - parent_before < GROWTH_MB
    assert worker_after - worker_before < GROWTH_MB
    assert executed >= PLANS // 2, "most instructions should get a plan"


def worker_pid(pipe: Pipeline) -> int:
    pid = pipe.motion_planner._worker.pid  # type: ignore[attr-defined]
    assert pid is not None, "the planner's worker is not running"
    return int(pid)
