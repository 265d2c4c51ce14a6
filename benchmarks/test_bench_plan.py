"""Planning benchmarks (`make bench`). Target: parse → trajectory ≤ 2 s median per paper
instruction, the planner's worker warm, physics excluded; physics is timed on its own."""

from __future__ import annotations

import pytest

from nlmanip.instruction import tasks_of
from nlmanip.pipeline import Pipeline
from nlmanip.stages.motion import MotionRequest

PAPER = [
    "take the spray",
    "clean with the spray",
    "put the spray on top of the tray",
    "use the drill",
    "grab the drill",
    "put the drill to the right of the spray",
]


@pytest.fixture(scope="module")
def pipe() -> Pipeline:
    p = Pipeline()
    p.execute("take the spray", "tabletop")  # warm: lexicon, worker, capability map, clouds
    yield p
    p.close()


@pytest.mark.parametrize("text", PAPER)
def test_plan(benchmark, pipe: Pipeline, text: str) -> None:  # type: ignore[no-untyped-def]
    """Parse, ground, grasp and motion planning in the warm worker; no physics."""
    scene = pipe.scene("tabletop")
    world = pipe.world(scene)
    start_q = tuple(float(v) for v in world.arm_q())
    world.close()

    def run() -> int:
        ground = pipe.ground(text, scene, seed=0)
        request = MotionRequest(scene, tasks_of(ground), start_q, dict(pipe.settings.components))
        return len(pipe.plan_motion(request).steps)

    steps = benchmark.pedantic(run, rounds=3, iterations=1, warmup_rounds=0)
    assert steps >= 3


@pytest.mark.parametrize("text", ["take the spray", "put the drill to the right of the spray"])
def test_physics(benchmark, pipe: Pipeline, text: str) -> None:  # type: ignore[no-untyped-def]
    """Executing a planned instruction in pybullet (simulated seconds run faster than real)."""
    scene = pipe.scene("tabletop")
    world = pipe.world(scene)
    ground = pipe.ground(text, scene, seed=0)
    request = MotionRequest(
        scene, tasks_of(ground), tuple(world.arm_q()), dict(pipe.settings.components)
    )
    plan = pipe.plan_motion(request)
    world.close()

    def run() -> float:
        fresh = pipe.world(scene)
        try:
            return pipe.simulate(fresh, plan).simulated_s
        finally:
            fresh.close()

    simulated = benchmark.pedantic(run, rounds=2, iterations=1, warmup_rounds=0)
    assert simulated > 1.0
