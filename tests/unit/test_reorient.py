"""Reorientation: which planning errors a turn may mend, where the turned object is set down,
and how an attempt that turned it reports itself."""

from __future__ import annotations

import math
from types import SimpleNamespace

import pytest

from nlmanip.errors import NoGraspFound, NotExecutable
from nlmanip.geometry import Pose
from nlmanip.reorient import SHIFTS_M, _spots, may_turn
from nlmanip.stages.motion import TaskGoal

USE = TaskGoal("device_use", "use", "drill_1")


def test_only_an_unreachable_use_grasp_of_an_object_not_in_hand_is_turned_for() -> None:
    assert may_turn(NoGraspFound("no reachable use grasp"), (USE,), None)
    assert not may_turn(NotExecutable("no room under the shelf"), (USE,), None)
    pick = TaskGoal("pick_and_place", "take", "drill_1")
    assert not may_turn(NoGraspFound("no reachable pick grasp"), (pick,), None)
    assert not may_turn(NoGraspFound("no use grasp"), (), None)
    held = SimpleNamespace(object_id="drill_1")
    assert not may_turn(NoGraspFound("no use grasp"), (USE,), held)  # type: ignore[arg-type]


def test_a_turned_object_is_set_down_where_it_stood_else_a_little_off_it() -> None:
    spots = _spots(Pose((0.6, 0.3, 0.0)))
    assert spots[0] == (0.6, 0.3, 0.0)
    r = math.hypot(0.6, 0.3)
    assert math.hypot(*spots[1][:2]) == pytest.approx(r - SHIFTS_M)  # nearer
    assert all(math.dist(s, spots[0]) == pytest.approx(SHIFTS_M) for s in spots[1:])
    assert len(set(spots)) == 5


def test_a_device_turned_from_the_hand_is_judged_against_how_it_stood() -> None:
    """Held, the spray hangs tilted in the hand: set down upright it has turned 30° from the
    pose the attempt began with but not from the one it stood in before it was picked, and
    that one is the upright it must keep; it is also where the turn sets it down."""
    from nlmanip.geometry import quaternion_from_yaw
    from nlmanip.reorient import Turn, standing_pose, turn_failure
    from nlmanip.stages.motion import MotionPlan

    stood = Pose((0.6, 0.3, 0.0), quaternion_from_yaw(0.0))
    s = math.sin(math.radians(15))
    tilted = Pose((0.55, 0.3, 0.2), (s, 0.0, 0.0, math.cos(math.radians(15))))  # 30° about x
    upright = Pose((0.6, 0.3, 0.0), quaternion_from_yaw(math.radians(180)))
    held = SimpleNamespace(object_id="spray_1", picked_from=stood)
    scene = SimpleNamespace(get=lambda oid: SimpleNamespace(pose=tilted))
    assert standing_pose(scene, "spray_1", held) == stood  # type: ignore[arg-type]
    assert standing_pose(scene, "spray_1", None) == tilted  # type: ignore[arg-type]
    raw = SimpleNamespace(
        forbidden_contacts=(),
        details={},
        initial_poses={"spray_1": tilted},
        final_poses={"spray_1": upright},
        held=None,
    )
    turn = Turn("spray_1", 180, MotionPlan((), "integrated", 0.0, {}))
    assert "tipped over" in (turn_failure(turn, raw) or "")  # type: ignore[arg-type]
    assert turn_failure(turn, raw, held) is None  # type: ignore[arg-type]


def test_failed_grasps_are_those_physics_refused_of_the_first_tasks_object() -> None:
    from nlmanip.recovery import Attempt, _failed_grasps
    from nlmanip.stages.grasp import Grasp

    def grasp(x: float) -> Grasp:
        return Grasp("drill", "use", "dlr_hit_ii", 0.5, Pose((x, 0.0, 0.0)), {}, (), 0.1, ())

    def attempt(n: int, failure: str, g: Grasp, oid: str = "drill_1") -> Attempt:
        step = SimpleNamespace(object_id=oid, grasp=g)
        plan = SimpleNamespace(steps=(step,))
        sim = SimpleNamespace(failure=failure, success=False)
        return Attempt(n, plan, sim)  # type: ignore[arg-type]

    done = [
        attempt(1, "trigger not pressed: …", grasp(0.0)),
        attempt(2, "missed the goal: …", grasp(0.1)),  # says nothing about the grasp
        attempt(3, "dropped: …", grasp(0.2), oid="spray_1"),  # another object
        attempt(4, "dropped: …", grasp(0.3)),
    ]
    assert [g.hand_pose_object.position[0] for g in _failed_grasps(done, (USE,))] == [0.0, 0.3]
    assert _failed_grasps(done, ()) == ()


def test_open_spots_lie_in_reach_clear_of_every_other_object_nearest_first() -> None:
    from nlmanip.objectdb.extents import extent_of
    from nlmanip.pipeline import Pipeline
    from nlmanip.reorient import OPEN_SPOTS, open_spots

    scene = Pipeline().scene("tabletop")
    drill = scene.get("drill_1")
    spots = open_spots(scene, "drill_1", drill.pose, drill.pose.yaw_rad)
    assert 0 < len(spots) <= OPEN_SPOTS
    distances = [math.dist(s[:2], drill.pose.position[:2]) for s in spots]
    assert distances == sorted(distances)
    inner = min(extent_of(drill.entry.require_cloud()).half_size_xy)
    for x, y, z in spots:
        assert scene.reach.min_m <= math.hypot(x, y) <= scene.reach.max_m
        assert z == drill.pose.position[2]
        for other in scene:
            if other.id != "drill_1":
                # footprints whose inscribed circles overlap overlap, whatever their yaws
                other_inner = min(extent_of(other.entry.require_cloud()).half_size_xy)
                assert math.dist((x, y), other.pose.position[:2]) > inner + other_inner


def test_a_turn_that_moved_the_object_says_where_to() -> None:
    from nlmanip.reorient import Turn
    from nlmanip.stages.motion import MotionPlan

    plan = MotionPlan((), "integrated", 0.0, {})
    assert Turn("drill_1", 90, plan, moved_to=(0.45, -0.1)).describe() == (
        "moved drill_1 to (0.45, -0.10) m and turned it by +90°"
    )
    assert Turn("drill_1", 0, plan, moved_to=(0.45, -0.1)).describe() == (
        "moved drill_1 to (0.45, -0.10) m"
    )
    assert Turn("drill_1", 90, plan).describe() == "turned drill_1 by +90° where it stands"
