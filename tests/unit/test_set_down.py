"""The set-down planned again from where the object sits in the hand (`nlmanip.set_down`)."""

from __future__ import annotations

import math
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from nlmanip.geometry import Pose
from nlmanip.instruction import tasks_of
from nlmanip.pipeline import Pipeline
from nlmanip.set_down import can_tip, off_plan, simulate_looking, split_after_lift
from nlmanip.stages.grasp import Grasp
from nlmanip.stages.motion import MotionPlan, MotionRequest, MotionStep, TaskGoal, Trajectory
from nlmanip.stages.simulate import InHand, RobotState, SimulationOutcome

UPRIGHT = (0.0, 0.0, 0.0, 1.0)
GRASP = Grasp("drill", "pick", "dlr_hit_ii", 1.0, Pose((0.0, 0.0, 0.1), UPRIGHT), {}, (), 0.05, ())
RELEASE = Pose((0.6, -0.2, 0.3), UPRIGHT)


def _plan(*phases: str) -> MotionPlan:
    still = Trajectory(np.zeros((1, 7)), np.zeros(1))
    steps = tuple(
        MotionStep(
            phase,
            still,
            "hold",
            0,
            "drill_1",
            GRASP,
            hand_pose_world=RELEASE if phase == "place" else None,
        )
        for phase in phases
    )
    return MotionPlan(steps, "integrated", 0.0)


def _held(object_in_hand: Pose) -> InHand:
    return InHand("drill_1", GRASP, object_in_hand, {}, {}, Pose((0.6, 0.0, 0.0), UPRIGHT))


def test_a_clause_that_carries_its_object_is_looked_at_after_the_lift() -> None:
    carried = _plan("approach", "grasp", "lift", "transport", "place", "release", "retreat")
    assert split_after_lift(carried) == 3
    # taken, or used where it is lifted: nothing to set down, one run
    assert split_after_lift(_plan("approach", "grasp", "lift")) is None
    assert split_after_lift(_plan("approach", "grasp", "lift", "press")) is None


def test_off_plan_is_where_the_object_held_as_it_is_would_be_let_go() -> None:
    steps = _plan("transport", "place").steps
    as_planned = GRASP.hand_pose_object.inverse()
    moved, turned = off_plan(steps, _held(as_planned)) or (1.0, 1.0)
    assert moved == pytest.approx(0.0, abs=1e-9) and turned == pytest.approx(0.0, abs=1e-6)
    # hung 11° about the hand's x axis, its frame 10 cm below the hand swings out sideways
    c, s = math.cos(math.radians(11) / 2), math.sin(math.radians(11) / 2)
    tilted = Pose((0.0, 0.0, 0.0), (s, 0.0, 0.0, c)).compose(as_planned)
    moved, turned = off_plan(steps, _held(tilted)) or (0.0, 0.0)
    assert turned == pytest.approx(11.0, abs=1e-6)
    assert moved == pytest.approx(2 * 0.1 * math.sin(math.radians(11) / 2), abs=1e-9)
    # another object in the hand: this plan sets nothing of it down
    other = InHand("mug_1", GRASP, tilted, {}, {}, Pose((0.6, 0.0, 0.0), UPRIGHT))
    assert off_plan(steps, other) is None


def test_a_put_runs_in_two_parts_and_looks_at_the_object_between_them() -> None:
    pipe = Pipeline()
    try:
        result = pipe.execute(
            "put the drill to the right of the spray", pipe.scene("tabletop"), 0, attempts=1
        )
    finally:
        pipe.close()
    attempt = result.attempts[0]
    assert attempt.plan is not None and attempt.simulation is not None
    details = attempt.plan.details
    assert "set_down_off_m" in details and "set_down_replanned" in details
    phases = [s.phase for s in attempt.plan.steps]
    assert phases[:3] == ["approach", "grasp", "lift"] and "place" in phases
    # the two runs make one outcome: from the start of the first to the end of the second
    assert set(attempt.simulation.initial_poses) == set(attempt.simulation.final_poses)
    assert attempt.simulation.simulated_s > attempt.plan.duration_s


def test_the_rest_goes_on_in_the_world_the_lift_left_with_nothing_put_back() -> None:
    """The second part starts from the world as the first ended, nothing teleported: putting
    the fingers and the object back where they were measured stops them dead, and settling
    again holds the arm still a second time."""
    pipe = Pipeline()
    try:
        scene = pipe.scene("tabletop")
        ground = pipe.ground("take the spray", scene, seed=0)
        world = pipe.world(scene)
        request = MotionRequest(
            scene, tasks_of(ground), tuple(float(v) for v in world.arm_q()),
            dict(pipe.settings.components), 0,
        )  # fmt: skip
        plan = pipe.plan_motion(request)
        lifted = pipe.simulate(world, plan)
        end = lifted.robot_end
        assert end is not None and end.in_hand is not None
        oid = end.in_hand.object_id
        after = pipe.simulate(world, replace(plan, steps=()), end)
        assert after.initial_poses == lifted.final_poses
        assert after.simulated_s < lifted.simulated_s / 4  # the end's settling alone
        assert after.held == oid
    finally:
        pipe.close()


class _Physics:
    """A stand-in pipeline for the two-part run alone (the real one runs above): its physics
    leaves the object in the hand as `held_as` has it and changes nothing else; its planner
    plans a set-down and, after it, a second clause."""

    def __init__(self, held_as: Pose) -> None:
        self.held_as = held_as
        self.runs: list[tuple[str, ...]] = []
        self.plans = 0
        self.settings = SimpleNamespace(components={})

    def simulate(
        self, world: object, plan: MotionPlan, start: object, progress: object
    ) -> SimulationOutcome:
        self.runs.append(tuple(s.phase for s in plan.steps))
        in_hand = _held(self.held_as)
        end = RobotState((0.0,) * 7, in_hand if plan.steps[-1].phase == "lift" else None)
        pose = {"drill_1": Pose((0.6, 0.0, 0.0), UPRIGHT)}
        return SimulationOutcome(
            False, None, pose, pose, "drill_1" if end.in_hand else None, False, None,
            simulated_s=1.0, robot_end=end,
        )  # fmt: skip

    def plan_motion(self, request: object) -> MotionPlan:
        self.plans += 1
        again = _plan("transport", "place", "release", "retreat").steps
        use = _plan("approach", "grasp", "lift", "press").steps
        later = tuple(replace(s, clause=1) for s in use)
        return MotionPlan(again + later, "integrated", 0.1)


def _two_parts(held_as: Pose, first_clause: bool = False) -> tuple[_Physics, MotionPlan]:
    stand_in = _Physics(held_as)
    scene = Pipeline().scene("tabletop")
    plan = _plan("approach", "grasp", "lift", "transport", "place", "release", "retreat")
    ran, outcome = simulate_looking(
        stand_in,  # type: ignore[arg-type]
        stand_in,  # type: ignore[arg-type]
        None,  # type: ignore[arg-type]
        scene,
        (TaskGoal("pick_and_place", "put", "drill_1", "tray_1", "on"),),
        plan,
        None,
        0,
        first_clause=first_clause,
    )
    assert outcome.simulated_s == 2.0  # one outcome of both runs
    return stand_in, ran


def test_an_object_held_as_planned_is_set_down_as_planned() -> None:
    stand_in, ran = _two_parts(GRASP.hand_pose_object.inverse())
    assert stand_in.runs == [
        ("approach", "grasp", "lift"),
        ("transport", "place", "release", "retreat"),
    ]
    assert stand_in.plans == 0 and ran.details["set_down_replanned"] is False


def test_an_object_off_plan_in_the_hand_has_its_set_down_planned_again() -> None:
    slid = Pose((0.0, 0.02, 0.0), UPRIGHT).compose(GRASP.hand_pose_object.inverse())
    stand_in, ran = _two_parts(slid)
    assert stand_in.plans == 1 and ran.details["set_down_replanned"] is True
    assert ran.details["set_down_off_m"] == pytest.approx(0.02)
    assert [s.clause for s in ran.steps].count(1) == 4  # the rest of the run, as planned again
    # a turn's plan stops at the turn: so does its set-down planned again
    _, turned = _two_parts(slid, first_clause=True)
    assert {s.clause for s in turned.steps} == {0}


def test_what_stands_taller_than_its_base_is_wide_can_tip_over() -> None:
    pipe = Pipeline()
    tabletop, kitchen = pipe.scene("tabletop"), pipe.scene("kitchen")
    assert can_tip(tabletop.get("drill_1").entry) and can_tip(tabletop.get("spray_bottle_1").entry)
    assert not can_tip(kitchen.get("knife_1").entry) and not can_tip(tabletop.get("plate_1").entry)
