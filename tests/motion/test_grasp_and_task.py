"""Grasp and task planned together: a grasp the arm reaches but cannot finish the task with
makes way for the next one (the integrated planner's point, paper §4.3)."""

from __future__ import annotations

from pathlib import Path

import nlmanip_motion_ompl.phases as phases
import numpy as np
import pytest
from nlmanip_motion_ompl.solve import Solver

from nlmanip.errors import NotExecutable
from nlmanip.instruction import tasks_of
from nlmanip.pipeline import Pipeline
from nlmanip.stages.motion import MotionPlan, MotionRequest

# The glass's first reachable grasp holds it so low that the fingers would hit the bowl's rim
# on the way down into it; a later, higher one goes in.
SCENE = """
name: glass_and_bowl
table: {center: [0.575, 0.0, -0.025], size: [0.85, 1.4, 0.05]}
reach: {min: 0.28, max: 0.85}
objects:
  - {id: glass_1, name: glass, pose: {position: [0.45, -0.20, 0.0], orientation: [0, 0, 0, 1]}}
  - {id: bowl_1, name: bowl, pose: {position: [0.55, 0.15, 0.0], orientation: [0, 0, 0, 1]}}
"""


def _plan(tmp_path: Path) -> MotionPlan:
    path = tmp_path / "glass_and_bowl.yaml"
    path.write_text(SCENE)
    pipe = Pipeline()
    solver = Solver("integrated")
    try:
        scene = pipe.scene(str(path))
        world = pipe.world(scene)
        q0 = tuple(float(v) for v in world.arm_q())  # type: ignore[attr-defined]
        world.close()
        grounded = pipe.ground("put the glass inside the bowl", scene, seed=0)
        components = dict(pipe.settings.components)
        return solver.solve(MotionRequest(scene, tasks_of(grounded), q0, components, seed=0))
    finally:
        solver.close()
        pipe.close()


def test_a_grasp_that_cannot_place_makes_way_for_one_that_can(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    plan = _plan(tmp_path)
    phases_done = [s.phase for s in plan.steps]
    assert phases_done[:4] == ["approach", "grasp", "lift", "transport"]
    assert "place" in phases_done and "release" in phases_done
    place = next(s for s in plan.steps if s.phase == "place")
    goal = np.array(place.goal["pose"]["position"])  # type: ignore[index]
    assert np.hypot(goal[0] - 0.55, goal[1] - 0.15) < 0.05
    # with only the first reachable grasp, the same request cannot be placed
    monkeypatch.setattr(phases, "GRASPS_TRIED", 1)
    with pytest.raises(NotExecutable, match="cannot place glass_1 inside of bowl_1"):
        _plan(tmp_path)
