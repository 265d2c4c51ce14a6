"""Closed-loop execution for real: a plan that loses its object is observed and planned again
from where physics left it — real parser, ICR, OMPL worker and pybullet physics."""

from __future__ import annotations

from dataclasses import replace

import pytest

from nlmanip.instruction import tasks_of
from nlmanip.pipeline import Pipeline
from nlmanip.recovery import execute_with_recovery
from nlmanip.scene import Scene
from nlmanip.stages.ground import GroundResult
from nlmanip.stages.motion import MotionPlan, MotionRequest, MotionStep, Trajectory

pytestmark = pytest.mark.slow


def _on_the_tabletop(pipe: Pipeline, text: str) -> tuple[Scene, GroundResult, MotionRequest]:
    """The shipped tabletop, `text` grounded in it, and the request that plans it from the
    robot's start (seed 0)."""
    scene = pipe.scene("tabletop")
    ground = pipe.ground(text, scene, seed=0)
    world = pipe.world(scene)
    start = tuple(float(v) for v in world.arm_q())
    world.close()
    components = dict(pipe.settings.components)
    return scene, ground, MotionRequest(scene, tasks_of(ground), start, components, seed=0)


def _opened_after_the_lift(plan: MotionPlan) -> MotionPlan:
    """The same plan with the hand opening fully once the lift is done (a release whose
    `hand_q` is None), still in the lift, before the robot looks at what it holds: the
    test's forced drop (a drop later on would go unseen by the plan of the set-down made
    after that look)."""
    steps: list[MotionStep] = []
    for step in plan.steps:
        steps.append(step)
        if step.phase == "lift":
            at = step.trajectory.waypoints_rad[-1:]
            still = Trajectory(at, step.trajectory.times_s[:1] * 0.0)
            steps.append(replace(step, hand="release", trajectory=still, hand_q=None))
            steps.append(replace(step, hand="hold", trajectory=still))
    return replace(plan, steps=tuple(steps))


def test_a_bottle_dropped_as_it_is_lifted_is_picked_up_again_and_put_on_the_tray() -> None:
    pipe = Pipeline()
    try:
        scene, ground, request = _on_the_tabletop(pipe, "put the bottle on the tray")
        tasks = request.tasks
        forced = _opened_after_the_lift(pipe.plan_motion(request))
        told: list[str] = []
        run = execute_with_recovery(
            pipe, scene, ground, tasks, seed=0, first_plan=forced, tell=lambda s, _: told.append(s)
        )
        first, *rest = run.attempts
        assert first.failure is not None and first.failure.startswith(
            "dropped: bottle_1 fell out of the hand during lift"
        )
        assert rest, "no second attempt after the drop"
        assert run.simulation is not None and run.simulation.success, run.attempts[-1].failure
        assert told.count("attempt") == len(run.attempts) and told.count("motion") >= 2
        # judged from where the bottle stood before the first attempt, not where it fell
        before = run.simulation.initial_poses["bottle_1"].position
        assert before == pytest.approx(scene.get("bottle_1").pose.position, abs=0.01)
        # the second plan starts from the world as the first left it: a fresh approach
        assert [s.phase for s in rest[0].plan.steps][:2] == ["approach", "grasp"]  # type: ignore[union-attr]
    finally:
        pipe.close()


def test_one_attempt_is_a_single_try() -> None:
    pipe = Pipeline()
    try:
        scene, ground, request = _on_the_tabletop(pipe, "put the bottle on the tray")
        tasks = request.tasks
        forced = _opened_after_the_lift(pipe.plan_motion(request))
        run = execute_with_recovery(pipe, scene, ground, tasks, attempts=1, first_plan=forced)
        assert len(run.attempts) == 1 and run.simulation is not None
        assert not run.simulation.success and (run.simulation.failure or "").startswith("dropped")
    finally:
        pipe.close()


def test_a_drill_whose_use_grasp_is_out_of_reach_is_turned_in_physics_first() -> None:
    """Turned 240° its trigger faces the robot: no use grasp can be reached where it stands,
    so the first attempt picks it up and sets it down turned — executed in physics — and the
    next attempt plans from where physics left it."""
    import math

    from nlmanip.geometry import Pose, quaternion_from_yaw

    pipe = Pipeline()
    try:
        scene = pipe.scene("tabletop")
        drill = scene.get("drill_1")
        turned = scene.with_pose(
            "drill_1", Pose(drill.pose.position, quaternion_from_yaw(math.radians(240)))
        )
        result = pipe.execute("use the drill", turned, seed=0, attempts=2)
        first = result.attempts[0]
        assert first.plan is not None and first.simulation is not None, first.failure
        goals = [s.goal for s in first.plan.steps if s.phase == "place"]
        assert all(g is not None and g["relation"] == "turned" for g in goals)
        # a turn the drill fell out of as it was lifted ends there: nothing to set down
        assert goals or "during lift" in (first.failure or ""), first.failure
        assert "turned" in (first.failure or ""), first.failure  # reoriented, or how it failed
        if len(result.attempts) > 1:
            # planned from the settled world: the drill where the turn's physics left it
            settled = first.simulation.final_poses["drill_1"].position
            assert settled != pytest.approx(drill.pose.position, abs=1e-4)
    finally:
        pipe.close()


def _trigger_left_alone(plan: MotionPlan, trigger: str, open_q: tuple[float, ...]) -> MotionPlan:
    """The same plan with the press step's trigger finger aimed at its open shape: the
    test's forced miss (the executor presses past the grasp's trigger joints)."""
    steps = []
    for step in plan.steps:
        if step.phase == "press" and step.grasp is not None:
            joints = {**step.grasp.joints, trigger: open_q}
            step = replace(step, grasp=replace(step.grasp, joints=joints))
        steps.append(step)
    return replace(plan, steps=tuple(steps))


def test_a_missed_trigger_sets_the_device_down_to_take_it_afresh() -> None:
    """Pressing again as it is held misses the same way: after an unpressed trigger the next
    attempt sets the spray down where it stood, turned, and lets go, rather than pressing
    again; once it stands, the attempt after plans its use from a fresh approach. (Here the
    forced miss opens the trigger finger, so the spray hangs loose in the hand and may land
    tipped: the run then ends, as a turn that tips its object ends one.)"""
    pipe = Pipeline()
    try:
        scene, ground, request = _on_the_tabletop(pipe, "clean with the spray")
        tasks = request.tasks
        spec = pipe.hand().spec
        trigger = spec.trigger_finger
        forced = _trigger_left_alone(
            pipe.plan_motion(request), trigger, tuple(spec.finger(trigger).open_q())
        )
        run = execute_with_recovery(pipe, scene, ground, tasks, seed=0, first_plan=forced)
        failures = [a.failure or "" for a in run.attempts]
        assert failures[0].startswith("trigger not pressed"), failures
        assert len(run.attempts) >= 2, failures
        turn = run.attempts[1].plan
        assert turn is not None, failures
        phases = [s.phase for s in turn.steps]
        # carried from the hand (no approach: it is held), set down turned, let go
        assert phases[0] == "transport" and phases[-2:] == ["release", "retreat"], phases
        goal = next(s.goal for s in turn.steps if s.phase == "place")
        assert goal is not None and goal["relation"] == "turned"
        if failures[1].startswith("reoriented"):
            assert "afresh" in failures[1] and len(run.attempts) == 3, failures
            again = run.attempts[2].plan
            assert again is not None
            assert [s.phase for s in again.steps][:2] == ["approach", "grasp"]
        else:
            assert "after being turned" in failures[1], failures
    finally:
        pipe.close()


def test_a_grasp_that_failed_in_physics_is_not_offered_again() -> None:
    """`MotionRequest.avoid`: the planner's own first choice, once it failed, gives way to
    another grasp of the same object — for both built-in planners."""
    from nlmanip.stages.grasp import same_grasp

    for planner in ("integrated", "decoupled"):
        pipe = Pipeline()
        pipe.settings = pipe.settings.with_components(motion=planner)
        try:
            _, _, request = _on_the_tabletop(pipe, "take the spray")
            first = pipe.plan_motion(request)
            taken = next(s.grasp for s in first.steps if s.grasp is not None)
            again = pipe.plan_motion(replace(request, avoid=(taken,)))
            other = next(s.grasp for s in again.steps if s.grasp is not None)
            assert same_grasp(taken, taken)
            assert not same_grasp(taken, other), planner
        finally:
            pipe.close()
