"""A carried object that leaves the hand is reported as dropped, in the phase it fell in —
real ICR, OMPL worker and pybullet physics, with the plan's grasp left open on purpose."""

from __future__ import annotations

from dataclasses import replace

import pytest

from nlmanip.instruction import tasks_of
from nlmanip.judge import judge
from nlmanip.pipeline import Pipeline
from nlmanip.stages.motion import MotionRequest

pytestmark = pytest.mark.slow


def test_a_grasp_that_never_closes_drops_the_bottle_in_the_lift() -> None:
    pipe = Pipeline()
    try:
        scene = pipe.scene("tabletop")
        grounded = pipe.ground("put the bottle on the tray", scene, seed=0)
        tasks = tasks_of(grounded)
        world = pipe.world(scene)
        start = tuple(float(v) for v in world.arm_q())
        plan = pipe.plan_motion(
            MotionRequest(scene, tasks, start, dict(pipe.settings.components), seed=0)
        )
        assert [s.phase for s in plan.steps][:3] == ["approach", "grasp", "lift"]
        # the same plan, but the fingers stay open where they should close on the bottle
        open_grasp = tuple(replace(s, hand="open") if s.phase == "grasp" else s for s in plan.steps)
        raw = pipe.simulate(world, replace(plan, steps=open_grasp))
        world.close()
        assert raw.details["dropped_in"] == {"bottle_1": "lift"}
        outcome = judge(pipe, scene, tasks, raw)
        assert not outcome.success
        assert outcome.failure is not None
        fell = "dropped: bottle_1 fell out of the hand during lift"
        assert outcome.failure.startswith(f"{fell} (missed the goal: bottle_1 is not on tray_1")
    finally:
        pipe.close()
