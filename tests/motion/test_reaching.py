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
        assert world.near(q, None, REACH_CLEARANCE_M) == ("glass_1",)
        assert world.near(q, None, 0.001) == ()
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


def test_on_its_way_to_a_wait_beside_the_spray_the_hand_keeps_clear_of_everything_else() -> None:
    """The drill's 5 cm wait is within the spray's margin, so no path keeps clear of all the
    objects; the path keeps clear of all but those its ends are near (paper seed 19: an
    unpadded path brushed the bottle over). The planner checks its path every 0.04 rad,
    so between checks the gap may shrink a little below the margin, not to nothing."""
    plan = plan_motion("tabletop", "use the drill")
    approach = next(s for s in plan.steps if s.phase == "approach")
    path = np.asarray(approach.trajectory.waypoints_rad)  # densified: every 0.02 rad or less
    pipe = Pipeline()
    world = pipe.world("tabletop")
    assert isinstance(world, PybulletWorld)
    try:
        shape = approach.hand_q
        ends = {*world.near(path[0], shape, REACH_CLEARANCE_M)}
        ends |= {*world.near(path[-1], shape, REACH_CLEARANCE_M)}
        assert ends  # the wait is near something: this is the case under test
        others = [o for o in world.bodies if o not in ends]
        gaps = []
        for q in path:
            world.near(q, shape, 0.0)  # puts the arm and hand at q
            gaps.append(min(_gap(world, o) for o in others))
        assert min(gaps) > REACH_CLEARANCE_M / 2
    finally:
        world.close()
        pipe.close()
