"""What the motion tests share: a motion plan for an instruction, planned in this process."""

from __future__ import annotations

from nlmanip_motion_ompl.solve import Solver

from nlmanip.instruction import tasks_of
from nlmanip.pipeline import Pipeline
from nlmanip.stages.motion import MotionPlan, MotionRequest


def plan_motion(scene_ref: str, text: str, **components: str) -> MotionPlan:
    """The integrated planner's plan for `text` in the scene (a name or a YAML path) from
    the arm's start, seed 0, with the settings' components and any `components` given."""
    pipe = Pipeline()
    solver = Solver("integrated")
    try:
        scene = pipe.scene(scene_ref)
        world = pipe.world(scene)
        q0 = tuple(float(v) for v in world.arm_q())  # type: ignore[attr-defined]
        world.close()
        grounded = pipe.ground(text, scene, seed=0)
        chosen = {**pipe.settings.components, **components}
        return solver.solve(MotionRequest(scene, tasks_of(grounded), q0, chosen, seed=0))
    finally:
        solver.close()
        pipe.close()
