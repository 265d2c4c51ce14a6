"""The integrated planner's grasp source: which grasp along which approach is tried first."""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest
from nlmanip_motion_ompl.solve import FIRM_EPSILON, Solver

from nlmanip.errors import NoGraspFound
from nlmanip.geometry import Pose


def proposals(epsilons: list[float]) -> list[float]:
    """ε of the grasps the source yields, in order, when approach k gives ε `epsilons[k]`."""
    directions = [np.array([1.0, 0.0, -float(k) / len(epsilons)]) for k in range(len(epsilons))]
    by_direction = {round(float(d[2]), 6): e for d, e in zip(directions, epsilons, strict=True)}

    def plan_grasp(name: str, kind: str, seed: int, approach_object: Any, support: Any) -> Any:
        return SimpleNamespace(epsilon=by_direction[round(float(approach_object[0][2]), 6)])

    solver = Solver("integrated")
    solver._capability = SimpleNamespace(approaches=lambda centre: directions)  # type: ignore[assignment]
    obj = SimpleNamespace(name="drill", entry=SimpleNamespace(kind="device"))
    table = SimpleNamespace(top_z=0.0)
    request = SimpleNamespace(scene=SimpleNamespace(get=lambda oid: obj, table=table), seed=0)
    pipe = SimpleNamespace(plan_grasp=plan_grasp)
    pose = Pose((0.5, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
    source = solver._integrated(pipe, request, "drill_1", pose, "pick", "dlr_hit_ii")  # type: ignore[arg-type]
    return [g.epsilon for g in source]


def test_a_weak_grasp_waits_for_the_firm_ones_of_later_approaches() -> None:
    weak, firm = FIRM_EPSILON / 2, 2 * FIRM_EPSILON
    assert proposals([weak, firm, weak / 2, firm * 1.5]) == [firm, firm * 1.5, weak, weak / 2]


def test_firm_grasps_keep_the_capability_map_order() -> None:
    assert proposals([0.04, 0.09, 0.05]) == [0.04, 0.09, 0.05]


def test_when_no_direction_gives_a_grasp_the_error_says_what_the_grasp_planner_said() -> None:
    def plan_grasp(name: str, kind: str, seed: int, approach_object: Any, support: Any) -> Any:
        raise NoGraspFound("no force-closure use grasp of screwdriver: none above the table")

    solver = Solver("integrated")
    directions = [np.array([0.3, 0.0, -0.95]), np.array([0.0, 0.3, -0.95])]
    solver._capability = SimpleNamespace(approaches=lambda centre: directions)  # type: ignore[assignment]
    obj = SimpleNamespace(name="screwdriver", entry=SimpleNamespace(kind="tool"))
    table = SimpleNamespace(top_z=0.0)
    request = SimpleNamespace(scene=SimpleNamespace(get=lambda oid: obj, table=table), seed=0)
    pipe = SimpleNamespace(plan_grasp=plan_grasp)
    pose = Pose((0.5, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
    source = solver._integrated(pipe, request, "screwdriver_1", pose, "use", "dlr_hit_ii")  # type: ignore[arg-type]
    with pytest.raises(NoGraspFound, match=r"2 approach directions.*none above the table"):
        list(source)
