"""A tool's working end brought over its target: where the arm cannot hold it there as it
holds the tool, the hand turns about the vertical through the working end."""

from __future__ import annotations

import math

import numpy as np
from motion_helpers import plan_motion
from nlmanip_motion_ompl.placing import _turned_about

from nlmanip.geometry import Pose, quaternion_from_yaw, rotation_matrix


def test_turning_about_a_point_keeps_that_point_and_turns_the_hand() -> None:
    hand = Pose((0.5, 0.1, 0.3), quaternion_from_yaw(0.2))
    point = np.array([0.6, 0.1, 0.1])
    turned = _turned_about(hand, point, math.pi / 2)
    # the hand's offset from the point, (-0.1, 0, 0.2), turns a quarter round; its height stays
    assert np.allclose(np.subtract(turned.position, point), (0.0, -0.1, 0.2), atol=1e-9)
    r0, r1 = rotation_matrix(hand.orientation), rotation_matrix(turned.orientation)
    assert math.isclose(
        math.atan2(r1[1, 0], r1[0, 0]) - math.atan2(r0[1, 0], r0[0, 0]), math.pi / 2
    )


def test_the_spoon_is_brought_over_the_glass_with_the_hand_turned() -> None:
    """Held from the side by its handle, the spoon has no IK over the glass as it was picked
    (every offset of the working end failed: NotExecutable); turned about its bowl it has."""
    plan = plan_motion("kitchen", "stir the glass with the spoon")
    apply = plan.steps[-1]
    assert apply.phase == "apply" and apply.object_id == "spoon_1"
    assert apply.goal is not None and apply.goal["reference"] == "glass_1"
    grasped = next(s for s in plan.steps if s.phase == "grasp")
    assert grasped.hand_pose_world is not None and apply.hand_pose_world is not None
    yaw = [
        math.atan2(r[1, 0], r[0, 0])
        for r in (
            rotation_matrix(p.orientation) for p in (grasped.hand_pose_world, apply.hand_pose_world)
        )
    ]
    turn = abs((yaw[1] - yaw[0] + math.pi) % (2 * math.pi) - math.pi)
    assert turn > math.radians(30)
