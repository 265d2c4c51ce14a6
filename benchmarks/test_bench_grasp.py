"""Grasp benchmarks (`make bench`). Target: median ≤ 0.5 s per object and task, finger
workspaces cached, given a set of approach directions.

Two sets: the 20 directions all around an object alone in free space (what `nlmanip grasp`
uses), and the 10 of the upper, robot-facing half a capability map would leave on a table.
"""

from __future__ import annotations

import numpy as np
import pytest

from nlmanip.geometry import sphere_directions
from nlmanip.pipeline import Pipeline

CASES = [
    ("spray_bottle", "use"),
    ("spray_bottle", "pick"),
    ("drill", "use"),
    ("drill", "pick"),
    ("knife", "use"),
    ("spoon", "use"),
    ("screwdriver", "use"),
    ("mug", "pick"),
    ("bottle", "pick"),
    ("bread", "pick"),
]
AROUND = sphere_directions(20)
#: Hand +z pointing down or sideways (from above the table), not up through it.
FROM_ABOVE = AROUND[AROUND[:, 2] < 0.1]


@pytest.fixture(scope="module")
def pipe() -> Pipeline:
    p = Pipeline()
    p.plan_grasp("glass", "pick")  # warm: workspaces, reach grids, clouds
    return p


@pytest.mark.parametrize("name,task", CASES)
@pytest.mark.parametrize("directions", ["around", "from_above"])
def test_grasp(benchmark, pipe: Pipeline, name: str, task: str, directions: str) -> None:  # type: ignore[no-untyped-def]
    approach = AROUND if directions == "around" else FROM_ABOVE

    def run() -> float:
        return pipe.plan_grasp(name, task, approach_object=np.array(approach)).epsilon

    eps = benchmark.pedantic(run, rounds=3, iterations=1, warmup_rounds=0)
    assert eps > 0
