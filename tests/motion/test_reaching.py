"""Reaching for a grasp: the empty hand keeps clear of the objects it passes, and waits
closer to the grasp where a bystander stands in the way of its usual wait."""

from __future__ import annotations

import numpy as np
import pytest
from motion_helpers import plan_motion
from nlmanip_motion_ompl.phases import PRE_GRASP_CLOSER_M, REACH_CLEARANCE_M
from nlmanip_sim_pybullet.quiet import pb
from nlmanip_sim_pybullet.world import PybulletWorld

from nlmanip.geometry import Pose
from nlmanip.pipeline import Pipeline


def test_an_empty_hand_a_few_millimetres_from_an_object_is_free_but_not_clear() -> None:
    # planned to touch nothing, the arm tracks its path a few millimetres off: a glass
    # brushed on the way to it fell over before it was grasped (kitchen, "put the glass
    # next to the bread", seed 1)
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


def test_the_drills_firmest_use_grasp_is_reached_from_closer_with_the_spray_in_the_way() -> None:
    # waiting 8 cm back, the wrist is in the spray: the use then fell to a grasp of ε 0.006,
    # which dropped the drill on paper seeds 3 and 11
    plan = plan_motion("tabletop", "use the drill")
    steps = {s.phase: s for s in plan.steps}
    grasp, wait = steps["grasp"], steps["approach"].hand_pose_world
    assert grasp.grasp is not None and grasp.grasp.epsilon > 0.03
    assert wait is not None and grasp.hand_pose_world is not None
    gap = np.subtract(grasp.hand_pose_world.position, wait.position)
    assert float(np.linalg.norm(gap)) == pytest.approx(PRE_GRASP_CLOSER_M, abs=1e-3)
