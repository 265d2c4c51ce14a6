"""Carrying: what the hand holds travels upright and is set down clear of its neighbours —
real parser, grounding, ICR grasps and OMPL worker; the plans measured in a pybullet world."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pybullet as pb
import pytest
from nlmanip_motion_ompl.placing import CARRY_TILT_RAD, SET_DOWN_CLEARANCE_M
from nlmanip_motion_ompl.solve import Solver

from nlmanip.errors import NotExecutable
from nlmanip.geometry import Pose, rotation_matrix
from nlmanip.instruction import tasks_of
from nlmanip.pipeline import Pipeline
from nlmanip.stages.motion import MotionPlan, MotionRequest, MotionStep
from nlmanip.stages.simulate import RobotWorld

pytestmark = pytest.mark.slow

PUTS = {
    "put the drill to the right of the spray": ("drill_1", ()),
    "put the spray on top of the tray": ("spray_bottle_1", ("tray_1",)),
}
SEEDS = (0, 1, 2, 3, 4, 5)


@pytest.fixture(scope="module")
def solver() -> Iterator[Solver]:
    solver = Solver("integrated")
    yield solver
    solver.close()


def _planned(pipe: Pipeline, solver: Solver, text: str, seed: int) -> MotionPlan | None:
    scene = pipe.scene("tabletop")
    world = pipe.world(scene)
    q0 = tuple(float(v) for v in world.arm_q())  # type: ignore[attr-defined]
    world.close()  # type: ignore[attr-defined]
    grounded = pipe.ground(text, scene, seed=seed)
    request = MotionRequest(scene, tasks_of(grounded), q0, dict(pipe.settings.components), seed)
    try:
        return solver.solve(request)
    except NotExecutable:
        return None  # no plan to measure: the property is about the plans made


def _object_along(world: RobotWorld, step: MotionStep) -> list[Pose]:
    assert step.grasp is not None
    in_hand = step.grasp.hand_pose_object.inverse()
    return [world.hand_pose(q).compose(in_hand) for q in step.trajectory.waypoints_rad]


def _tilt_rad(pose: Pose) -> float:
    return float(np.arccos(np.clip(rotation_matrix(pose.orientation)[2, 2], -1.0, 1.0)))


@pytest.mark.parametrize("text", sorted(PUTS))
def test_a_carried_object_stays_upright_and_is_set_down_clear_of_its_neighbours(
    pipeline: Pipeline, solver: Solver, text: str
) -> None:
    """A joint path between two upright poses may roll the hand about its axis (a drill
    pivoted to 33° in the grasp on one and fell out), and a goal the object is turned at
    covers a footprint its sampler never checked (a drill turned 45° came down on the plate's
    rim and fell over). (Where no goal has an upright way, a tilting one is taken: none of
    these.)"""
    active, supports = PUTS[text]
    world = pipeline.world("tabletop")
    planned = 0
    try:
        for seed in SEEDS:
            plan = _planned(pipeline, solver, text, seed)
            if plan is None:
                continue
            planned += 1
            steps = {s.phase: s for s in plan.steps}
            carried = _object_along(world, steps["transport"]) + _object_along(
                world, steps["place"]
            )
            worst = max(_tilt_rad(p) for p in carried)
            assert worst <= CARRY_TILT_RAD + 1e-3, f"seed {seed}: {np.degrees(worst):.0f}°"
            set_down = carried[-1]
            world.place_object(active, set_down)  # type: ignore[attr-defined]
            bodies = world.bodies  # type: ignore[attr-defined]
            for other, body in bodies.items():
                if other == active or other in supports:
                    continue
                near = pb.getClosestPoints(
                    bodies[active],
                    body,
                    SET_DOWN_CLEARANCE_M,
                    physicsClientId=world.client,  # type: ignore[attr-defined]
                )
                # checked held a little higher than it is let go (the table out of range)
                gap = min((c[8] for c in near), default=SET_DOWN_CLEARANCE_M)
                assert gap > SET_DOWN_CLEARANCE_M - 0.003, f"seed {seed}: {gap:.3f} m {other}"
    finally:
        world.close()  # type: ignore[attr-defined]
    assert planned >= len(SEEDS) // 2
