"""The pybullet world: the scene where it says, accurate IK, collisions found, objects carried."""

from __future__ import annotations

import numpy as np
import pybullet as pb
import pytest
from nlmanip_sim_pybullet.world import FLOOR_BELOW_TOP_M

from nlmanip.geometry import Pose, quaternion_from_matrix
from nlmanip.pipeline import Pipeline
from nlmanip.stages.simulate import Held, RobotWorld


@pytest.fixture(scope="module")
def world(pipeline: Pipeline) -> RobotWorld:
    w = pipeline.world("tabletop")
    yield w
    w.close()


def down(x: float, y: float, z: float) -> Pose:
    r = np.diag([1.0, -1.0, -1.0])  # hand +z pointing down
    return Pose((x, y, z), quaternion_from_matrix(r))


def test_objects_stand_where_the_scene_says(pipeline: Pipeline, world: RobotWorld) -> None:
    for obj in pipeline.scene("tabletop"):
        got = world.object_pose(obj.id)
        assert np.allclose(got.position, obj.pose.position, atol=1e-6), obj.id


def test_ik_is_accurate_to_a_millimetre(world: RobotWorld) -> None:
    rng = np.random.default_rng(0)
    solved = 0
    for _ in range(15):
        target = down(rng.uniform(0.35, 0.65), rng.uniform(-0.3, 0.3), rng.uniform(0.15, 0.35))
        q = world.inverse(target, world.arm_q())
        if q is None:
            continue
        solved += 1
        got = world.hand_pose(q)
        assert np.linalg.norm(np.subtract(got.position, target.position)) < 1e-3
        lo, hi = world.arm_limits()
        assert np.all(q >= lo - 1e-9) and np.all(q <= hi + 1e-9)
    assert solved >= 13


def test_the_hand_in_the_table_collides_and_above_it_does_not(world: RobotWorld) -> None:
    above = world.inverse(down(0.55, -0.15, 0.25), world.arm_q())
    into = world.inverse(down(0.55, -0.15, -0.02), world.arm_q())
    assert above is not None and into is not None
    assert world.is_valid(above)
    assert not world.is_valid(into)
    hits = world.collisions(into)  # type: ignore[attr-defined]
    assert any("table" in (a, b) for a, b, _ in hits)


def test_a_held_object_moves_with_the_hand(world: RobotWorld) -> None:
    q = world.inverse(down(0.55, -0.15, 0.30), world.arm_q())
    assert q is not None
    hand = world.hand_pose(q)
    held = Held("mug_1", Pose((0.0, 0.0, 0.12)))
    world.is_valid(q, held=held)
    mug = world.object_pose("mug_1")
    expected = hand.compose(held.object_in_hand)
    assert np.allclose(mug.position, expected.position, atol=1e-6)
    world.place_object("mug_1", Pose((0.68, 0.03, 0.0)))  # type: ignore[attr-defined]


def test_the_world_says_what_an_object_weighs_and_where(
    pipeline: Pipeline, world: RobotWorld
) -> None:
    drill = world.inertial("drill_1")
    entry = pipeline.catalog.get("drill")
    assert drill.mass_kg == pytest.approx(entry.mass_kg, rel=1e-3)
    assert drill.friction > 0 and drill.gravity_m_s2 == pytest.approx(9.81)
    # the centre of mass lies within the drill's body, above where it stands
    assert 0.0 < drill.com_object[2] < 0.22


def test_an_object_off_the_table_lands_on_the_floor(pipeline: Pipeline) -> None:
    scene = pipeline.scene("tabletop")
    w = pipeline.world(scene)
    try:
        beside = scene.table.center[1] + scene.table.size[1] / 2 + 0.3
        w.place_object("bottle_1", Pose((0.5, beside, 0.1)))
        for _ in range(480):  # 2 s at 240 Hz
            pb.stepSimulation(physicsClientId=w.client)  # type: ignore[attr-defined]
        floor = scene.table.top_z - FLOOR_BELOW_TOP_M
        assert w.object_pose("bottle_1").position[2] == pytest.approx(floor, abs=0.05)
    finally:
        w.close()
