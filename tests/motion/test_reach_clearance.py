"""The empty hand reaching for a grasp keeps clear of the objects it passes: planned to touch
nothing, the arm tracks its path a few millimetres off, and a glass brushed on the way to
it fell over before it was grasped (kitchen, "put the glass next to the bread", seed 1)."""

from __future__ import annotations

import numpy as np
from nlmanip_motion_ompl.phases import REACH_CLEARANCE_M
from nlmanip_sim_pybullet.quiet import pb
from nlmanip_sim_pybullet.world import PybulletWorld

from nlmanip.geometry import Pose
from nlmanip.pipeline import Pipeline


def test_an_empty_hand_a_few_millimetres_from_an_object_is_free_but_not_clear() -> None:
    pipe = Pipeline()
    world = pipe.world("kitchen")
    assert isinstance(world, PybulletWorld)
    try:
        q = world.inverse(Pose((0.45, 0.0, 0.25), (1.0, 0.0, 0.0, 0.0)), world.arm_q())
        assert q is not None and world.is_valid(q)
        hand = world.hand_pose(q)
        glass = world.object_pose("glass_1")
        # the glass slid in under the hand until the nearest gap is 2-8 mm
        gaps = []
        for z in np.linspace(hand.position[2], 0.0, 400):
            under = Pose((hand.position[0], hand.position[1], z), glass.orientation)
            world.place_object("glass_1", under)
            gaps.append(_gap(world, "glass_1"))
            if 0.002 < gaps[-1] < 0.008:
                break
        assert 0.002 < gaps[-1] < 0.008, gaps[-5:]
        assert world.is_valid(q)  # touching nothing
        assert not world.is_valid(q, clearance_m=REACH_CLEARANCE_M)  # but not clear of it
        assert world.is_valid(q, ignore=("glass_1",), clearance_m=REACH_CLEARANCE_M)
    finally:
        world.close()
        pipe.close()


def _gap(world: PybulletWorld, object_id: str) -> float:
    """The nearest distance between the robot and the object [m] (9 when beyond 5 cm)."""
    body = world.bodies[object_id]
    points = pb.getClosestPoints(world.robot, body, 0.05, physicsClientId=world.client)
    return min((p[8] for p in points), default=9.0)
