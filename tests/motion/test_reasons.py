"""Why a phase could not be planned: each reason once, with what was in the way named."""

from __future__ import annotations

from nlmanip_motion_ompl.reasons import Blocked, Reasons

from nlmanip.errors import NotExecutable
from nlmanip.geometry import Pose
from nlmanip.pipeline import Pipeline


def test_each_reason_is_said_once_with_everything_in_its_way() -> None:
    reasons = Reasons()
    assert not reasons and reasons.text("nothing tried") == "nothing tried"
    reasons.add("the pre-grasp pose collides", ["drill_1"])
    reasons.add("no IK for the pre-grasp pose")
    reasons.add("the pre-grasp pose collides", ["the table", "drill_1"])
    reasons.add_error(Blocked("the straight approach collides", ["spray_bottle_1"]))
    reasons.add_error(NotExecutable("no IK along the straight approach"))
    assert reasons.text("") == (
        "no IK along the straight approach; no IK for the pre-grasp pose; "
        "the pre-grasp pose collides (drill_1, the table); "
        "the straight approach collides (spray_bottle_1)"
    )
    assert str(Blocked("the straight approach collides")) == "the straight approach collides"


def test_the_world_names_what_a_configuration_runs_into() -> None:
    pipe = Pipeline()
    world = pipe.world("tabletop")
    try:
        drill = world.object_pose("drill_1")
        # the hand sunk into the drill, pointing down at it
        inside = Pose((drill.position[0], drill.position[1], 0.08), (1.0, 0.0, 0.0, 0.0))
        q = world.inverse(inside, world.arm_q())
        assert q is not None
        assert "drill_1" in world.in_the_way(q)
        assert not world.is_valid(q)
        # high above the table, nothing
        free = world.inverse(Pose((0.45, 0.0, 0.5), (1.0, 0.0, 0.0, 0.0)), world.arm_q())
        assert free is not None and world.is_valid(free)
        assert world.in_the_way(free) == ()
    finally:
        world.close()
        pipe.close()
