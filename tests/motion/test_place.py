"""Placing: a plan lets go only where the opened hand can draw back from the object."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from motion_helpers import plan_motion
from nlmanip_motion_ompl.arm_motions import ArmAt
from nlmanip_motion_ompl.phases import PhasePlanner
from nlmanip_motion_ompl.reasons import Reasons

from nlmanip.errors import NotExecutable
from nlmanip.geometry import Pose
from nlmanip.stages.motion import TaskGoal
from nlmanip.stages.simulate import Held
from nlmanip.stages.spatial import GoalPose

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


def test_a_place_the_opened_hand_cannot_draw_back_from_is_not_executable(tmp_path: Path) -> None:
    path = tmp_path / "glass_and_bowl.yaml"
    path.write_text(SCENE)
    # the grasp from above that reaches deep round the glass is the first one unchecked; the
    # checker's first choice fails earlier (the straight way down into the bowl collides)
    with pytest.raises(NotExecutable, match=r"glass_1 inside of bowl_1: .*cannot draw back"):
        plan_motion(str(path), "put the glass inside the bowl", grasp_checker="none")


def test_every_place_that_lets_go_ends_drawing_back() -> None:
    plan = plan_motion("tabletop", "put the spray on top of the tray")
    assert [s.phase for s in plan.steps][-3:] == ["place", "release", "retreat"]


def test_under_a_shelf_the_object_goes_in_level_and_the_hand_draws_back_out() -> None:
    plan = plan_motion("pantry", "put the mug under the shelf")
    steps = {s.phase: s for s in plan.steps}
    wait, release = steps["transport"].hand_pose_world, steps["place"].hand_pose_world
    out = steps["retreat"].hand_pose_world
    assert wait is not None and release is not None and out is not None
    # in and out along the same level line, not down from above the board
    assert abs(wait.position[2] - release.position[2]) < 1e-6
    assert abs(out.position[2] - release.position[2]) < 1e-6
    assert np.allclose(wait.position, out.position, atol=1e-6)
    # the hand waits out in front of the shelf (x 0.60-0.76): past its near edge
    assert wait.position[0] < 0.60 - 0.03
    assert steps["place"].goal is not None and steps["place"].goal["relation"] == "under"


def test_an_object_held_from_above_cannot_go_under_and_the_error_says_how() -> None:
    # "take the glass" grasps it from above; the next clause cannot slide that hand in
    with pytest.raises(NotExecutable, match=r"held from above.*'put the glass under the shelf'"):
        plan_motion("pantry", "take the glass and put it under the shelf")


class _WristWorld:
    """A stand-in world for the set-down order alone: its IK turns the wrist's last joint
    with the hand's yaw and leaves the others at zero (the real planner runs above)."""

    def arm_limits(self) -> tuple[np.ndarray, np.ndarray]:
        return np.full(7, -4.0), np.full(7, 4.0)

    def inverse(self, pose: Pose, seed: object = None) -> np.ndarray:
        q = np.zeros(7)
        q[6] = pose.yaw_rad
        return q


def test_set_downs_turn_the_object_the_way_that_moves_the_arm_least_first() -> None:
    world = _WristWorld()
    planner = PhasePlanner(
        world,  # type: ignore[arg-type]
        lambda *a: iter(()),
        {},
        dict,
        0,
        1.0,
        lambda oid: np.zeros((1, 3)),
        lambda oid: None,
    )
    goal = GoalPose(Pose((0.5, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)), 1.0)
    task = TaskGoal("pick_and_place", "put", "drill_1", "spray_1", "right_of", (goal,))
    at_q = np.zeros(7)
    at_q[6] = math.radians(100)  # the wrist already turned about 90°
    at = ArmAt(at_q, Pose((0.5, 0.0, 0.3), (0.0, 0.0, 0.0, 1.0)))
    held = Held("drill_1", Pose((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)))
    reasons = Reasons()
    downs = list(planner.placing._set_downs(task, held, at, lambda q: True, 0.008, reasons))
    yaws = [round(math.degrees(hand.yaw_rad)) for _, hand, _, _, _ in downs]
    assert yaws[:3] == [90, 135, 45] and len(yaws) == 8 and not reasons
    # a yaw kept as the goal has it is the only one
    kept = list(
        planner.placing._set_downs(
            replace(task, keep_yaw=True), held, at, lambda q: True, 0.0, Reasons()
        )
    )
    assert [round(math.degrees(h.yaw_rad)) for _, h, _, _, _ in kept] == [0]
