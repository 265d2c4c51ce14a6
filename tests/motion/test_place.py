"""Placing: a plan lets go only where the opened hand can draw back from the object."""

from __future__ import annotations

from pathlib import Path

import pytest
from nlmanip_motion_ompl.solve import Solver

from nlmanip.errors import NotExecutable
from nlmanip.instruction import tasks_of
from nlmanip.pipeline import Pipeline
from nlmanip.stages.motion import MotionPlan, MotionRequest

# A glass (11 cm) held from above sits with the fingers round it deep inside a 7 cm bowl:
# there the fingers cannot open without hitting the bowl's wall. Executed anyway, the open
# hand stayed round the glass and it counted as never let go (exit 4).
SCENE = """
name: glass_and_bowl
table: {center: [0.575, 0.0, -0.025], size: [0.85, 1.4, 0.05]}
reach: {min: 0.28, max: 0.85}
objects:
  - {id: glass_1, name: glass, pose: {position: [0.62, 0.28, 0.0], orientation: [0, 0, 0, 1]}}
  - {id: bowl_1, name: bowl, pose: {position: [0.55, -0.15, 0.0], orientation: [0, 0, 0, 1]}}
"""


def _plan(scene_ref: str, text: str) -> MotionPlan:
    pipe = Pipeline()
    solver = Solver("integrated")
    try:
        scene = pipe.scene(scene_ref)
        world = pipe.world(scene)
        q0 = tuple(float(v) for v in world.arm_q())  # type: ignore[attr-defined]
        world.close()
        grounded = pipe.ground(text, scene, seed=0)
        components = dict(pipe.settings.components)
        return solver.solve(MotionRequest(scene, tasks_of(grounded), q0, components, seed=0))
    finally:
        solver.close()
        pipe.close()


def test_a_place_the_opened_hand_cannot_draw_back_from_is_not_executable(tmp_path: Path) -> None:
    path = tmp_path / "glass_and_bowl.yaml"
    path.write_text(SCENE)
    with pytest.raises(NotExecutable, match=r"glass_1 inside of bowl_1: .*cannot draw back"):
        _plan(str(path), "put the glass inside the bowl")


def test_every_place_that_lets_go_ends_drawing_back() -> None:
    plan = _plan("tabletop", "put the spray on top of the tray")
    assert [s.phase for s in plan.steps][-3:] == ["place", "release", "retreat"]
