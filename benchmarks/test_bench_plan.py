"""Planning benchmarks (`make bench`), each against its target with the machine's noise
allowed for: parse → trajectory ≤ 0.5 s median per paper instruction (the planner's worker
warm, physics excluded), and physics at least 4× faster than real time (trajectory seconds
per second of simulation wall time). Each prints its median and the ratio to its target, and
fails when the target is missed by more than `NOISE`."""

from __future__ import annotations

import statistics

import pytest

from nlmanip.instruction import tasks_of
from nlmanip.pipeline import Pipeline
from nlmanip.stages.motion import MotionRequest

#: A median may miss its target by this share before the benchmark fails: two runs of the
#: same code on this machine differ by up to ~20 %.
NOISE = 0.25
PLANNING_TARGET_S = 0.5
REAL_TIME_TARGET = 4.0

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
    median = statistics.median(benchmark.stats.stats.data)
    print(f"\n{text}: planning median {median:.3f} s, target {PLANNING_TARGET_S} s, "
          f"ratio {median / PLANNING_TARGET_S:.2f}")  # fmt: skip
    assert median <= PLANNING_TARGET_S * (1 + NOISE), f"{median:.2f} s over {PLANNING_TARGET_S} s"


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
    wall = statistics.median(benchmark.stats.stats.data)
    faster = plan.duration_s / wall
    print(f"\n{text}: physics {wall:.2f} s for a {plan.duration_s:.2f} s trajectory "
          f"({simulated:.2f} s simulated): {faster:.2f}x real time, {simulated / wall:.2f}x "
          f"counting the settling; target {REAL_TIME_TARGET}x")  # fmt: skip
    assert faster >= REAL_TIME_TARGET / (1 + NOISE), f"{faster:.2f}x, target {REAL_TIME_TARGET}x"
