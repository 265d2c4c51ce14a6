"""The observe-and-replan loop's decisions, with a scripted pipeline and judge standing in for
the stages (the real stages run in tests/integration/test_recovery.py)."""

from __future__ import annotations

from dataclasses import replace
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest

import nlmanip.recovery as recovery
from nlmanip.errors import NotExecutable
from nlmanip.geometry import Pose
from nlmanip.stages.motion import MotionPlan, TaskGoal
from nlmanip.stages.simulate import RobotState, SimulationOutcome

TASKS = (TaskGoal("pick_and_place", "put", "x_1", "y_1", "on"),)


class World:
    def arm_q(self) -> np.ndarray:
        return np.zeros(7)

    def close(self) -> None:
        pass


class Scene:
    """Records the poses the loop observed."""

    def __init__(self, poses: dict[str, Pose] | None = None) -> None:
        self.poses = poses or {}
        self.name = "scripted"

    def with_pose(self, oid: str, pose: Pose) -> Scene:
        return Scene({**self.poses, oid: pose})


class Scripted:
    """Plans always; each simulation reports the next of `failures` as its judged failure."""

    def __init__(self, failures: list[str | None], plan_error: int | None = None) -> None:
        self.failures = failures
        self.settings = SimpleNamespace(components={"motion": "scripted"})
        self.requests: list[Any] = []
        self.plan_error = plan_error
        self.ran = 0
        self.attempt = 1
        self.planned_in: list[int] = []

    def world(self, scene: Any) -> World:
        return World()

    def plan_motion(self, request: Any) -> MotionPlan:
        self.requests.append(request)
        self.planned_in.append(self.attempt)  # what observers are told
        if self.plan_error is not None and len(self.requests) == self.plan_error:
            raise NotExecutable("no IK for the grasp")
        return MotionPlan((), "scripted", 0.0)

    def simulate(
        self, world: Any, plan: Any, start: Any, progress: Any = None
    ) -> SimulationOutcome:
        self.ran += 1
        here = Pose((0.1 * self.ran, 0.0, 0.0))
        return SimulationOutcome(
            False, None, {"x_1": Pose((0.0, 0.0, 0.0))}, {"x_1": here}, None, False, None,
            robot_end=RobotState((0.0,) * 7),
        )  # fmt: skip

    def resample_goals(self, ground: Any, scene: Any, seed: int, viewer: Any) -> Any:
        return SimpleNamespace(goals=((),))


@pytest.fixture
def judged(monkeypatch: pytest.MonkeyPatch) -> list[str | None]:
    failures: list[str | None] = []

    def judge(pipe: Scripted, scene: Any, tasks: Any, raw: SimulationOutcome, *_: Any) -> Any:
        failure = pipe.failures[pipe.ran - 1]
        failures.append(failure)
        return replace(raw, success=failure is None, failure=failure)

    monkeypatch.setattr(recovery, "judge", judge)
    return failures


def run(pipe: Scripted, attempts: int = 3) -> recovery.Execution:
    return recovery.execute_with_recovery(
        pipe,  # type: ignore[arg-type]
        Scene(),  # type: ignore[arg-type]
        SimpleNamespace(),  # type: ignore[arg-type]
        TASKS,
        seed=5,
        attempts=attempts,
    )


def test_a_drop_is_tried_again_from_where_physics_left_it(judged: list[str | None]) -> None:
    pipe = Scripted(["dropped: x_1 fell out of the hand during lift", None])
    execution = run(pipe)
    assert [a.failure for a in execution.attempts] == [pipe.failures[0], None]
    assert execution.simulation is not None and execution.simulation.success
    # the second plan starts where the first run left the object, with the next seed
    second = pipe.requests[1]
    assert second.scene.poses["x_1"].position == (0.1, 0.0, 0.0) and second.seed == 6
    # judged from before the first attempt to after the last
    assert execution.simulation.initial_poses["x_1"].position == (0.0, 0.0, 0.0)
    assert pipe.planned_in == [1, 2]  # stage observers hear which attempt each stage is in


@pytest.mark.parametrize(
    "failure",
    [
        "forbidden contact: middle touched E of x_1",
        "knocked over: z_1 moved 4.0 cm",
        "dropped: x_1 fell out of the hand during lift (knocked over: z_1 moved 4.0 cm)",
        "tipped over: x_1 ended 80° from upright (at most 25)",
    ],
)
def test_harm_and_failures_a_retry_cannot_mend_end_the_run_at_once(
    judged: list[str | None], failure: str
) -> None:
    execution = run(Scripted([failure, None, None]))
    assert len(execution.attempts) == 1 and execution.attempts[0].failure == failure


def test_it_stops_after_the_attempts_it_was_given(judged: list[str | None]) -> None:
    execution = run(Scripted(["trigger not pressed: …"] * 5), attempts=3)
    assert len(execution.attempts) == 3 and execution.simulation is not None
    assert not execution.simulation.success


def test_a_replan_that_finds_nothing_ends_the_run_with_its_error(judged: list[str | None]) -> None:
    execution = run(Scripted(["missed the goal: …", None], plan_error=2))
    assert [a.number for a in execution.attempts] == [1, 2]
    assert isinstance(execution.error, NotExecutable) and execution.error.exit_status == 3
    assert execution.attempts[1].to_json() == {
        "attempt": 2, "failure": "NotExecutable: no IK for the grasp", "steps": 0
    }  # fmt: skip
