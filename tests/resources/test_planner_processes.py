"""The planner's worker process under timeout, cancel, kill -9, an exception and a dead parent:
a typed error every time, nothing left behind (/proc, not psutil), and the next plan works.

Real components throughout: the NLTK parser, ICR grasps, OMPL in its worker, pybullet.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
from collections.abc import Iterator
from dataclasses import replace

import pytest
from proc_scan import left_behind, wait_until_none_left, workers_of

from nlmanip.config import PlanningLimits
from nlmanip.errors import NlmanipError, PlanningCancelled, PlanningTimeout, StageFailed
from nlmanip.instruction import tasks_of
from nlmanip.pipeline import Pipeline
from nlmanip.stages.motion import MotionPlan, MotionRequest

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def request_() -> MotionRequest:
    return take_the_spray(Pipeline())


def take_the_spray(pipe: Pipeline) -> MotionRequest:
    scene = pipe.scene("tabletop")
    world = pipe.world(scene)
    try:
        start_q = tuple(float(v) for v in world.arm_q())
    finally:
        world.close()
    ground = pipe.ground("take the spray", scene, seed=1)
    return MotionRequest(scene, tasks_of(ground), start_q, dict(pipe.settings.components), seed=1)


@pytest.fixture
def pipe() -> Iterator[Pipeline]:
    """A pipeline whose workers are checked to be gone after the test (beyond what already
    ran before it: other tests' children are not this test's to judge)."""
    before = {p.pid for p in left_behind()}
    pipeline = Pipeline()
    yield pipeline
    pipeline.close()
    left = [p for p in wait_until_none_left() if p.pid not in before]
    assert not left, f"left behind: {left}"


def worker_pid(pipe: Pipeline) -> int | None:
    return pipe.motion_planner._worker.pid  # type: ignore[attr-defined]


def planning_in_background(
    pipe: Pipeline, request: MotionRequest
) -> tuple[threading.Thread, list[object]]:
    """`plan_motion` on a thread (as the app runs it); the list gets its plan or error."""
    outcome: list[object] = []

    def run() -> None:
        try:
            outcome.append(pipe.plan_motion(request))
        except NlmanipError as exc:
            outcome.append(exc)

    thread = threading.Thread(target=run)
    thread.start()
    deadline = time.monotonic() + 10
    while worker_pid(pipe) is None and time.monotonic() < deadline:
        time.sleep(0.01)
    assert worker_pid(pipe) is not None, "the worker never started"
    return thread, outcome


def assert_no_worker(pipe: Pipeline) -> None:
    assert worker_pid(pipe) is None
    assert not workers_of(os.getpid()), workers_of(os.getpid())


def test_a_plan_past_the_limit_is_a_typed_timeout_and_the_worker_is_killed(
    pipe: Pipeline, request_: MotionRequest
) -> None:
    pipe.plan_motion(request_)  # warm: the limit then cuts into planning itself
    # far under a warm repeat plan (~0.1 s: its grasps come from the grasp store), so the
    # limit, not the planner, ends it
    slow = replace(request_, limits=PlanningLimits(timeout_s=0.005))
    start = time.perf_counter()
    with pytest.raises(PlanningTimeout) as caught:
        pipe.plan_motion(slow)
    assert time.perf_counter() - start < 2.0
    assert caught.value.exit_status == 3 and caught.value.limit_s == 0.005
    assert "NLMANIP_PLANNING_TIMEOUT_S" in caught.value.message
    assert "timeout_s" in caught.value.message
    assert_no_worker(pipe)
    assert isinstance(pipe.plan_motion(request_), MotionPlan)


def test_the_settings_limit_applies_when_the_request_sets_none(
    request_: MotionRequest, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("NLMANIP_PLANNING_TIMEOUT_S", "0.01")
    pipe = Pipeline()
    try:
        assert pipe.settings.planning.timeout_s == 0.01
        with pytest.raises(PlanningTimeout, match=r"0\.01 s limit"):
            pipe.plan_motion(request_)
        assert_no_worker(pipe)
    finally:
        pipe.close()


def test_close_from_another_thread_mid_plan_cancels_it_and_kills_the_worker(
    pipe: Pipeline, request_: MotionRequest
) -> None:
    thread, outcome = planning_in_background(pipe, request_)
    time.sleep(0.3)  # inside the cold worker's start-up and planning (~2 s)
    start = time.perf_counter()
    pipe.close()  # what Escape in the app does
    closing_s = time.perf_counter() - start
    thread.join(timeout=10)
    assert not thread.is_alive()
    assert len(outcome) == 1 and isinstance(outcome[0], PlanningCancelled), outcome
    assert closing_s < 1.0
    assert_no_worker(pipe)
    assert isinstance(pipe.plan_motion(request_), MotionPlan)


def test_a_worker_killed_by_signal_9_is_a_stage_failure_and_the_next_plan_restarts_it(
    pipe: Pipeline, request_: MotionRequest
) -> None:
    thread, outcome = planning_in_background(pipe, request_)
    pid = worker_pid(pipe)
    assert pid is not None
    time.sleep(0.3)
    os.kill(pid, signal.SIGKILL)
    thread.join(timeout=10)
    assert not thread.is_alive()
    assert len(outcome) == 1 and isinstance(outcome[0], StageFailed), outcome
    assert "killed by signal 9" in outcome[0].message and outcome[0].stage == "motion"
    assert_no_worker(pipe)
    start = time.perf_counter()
    assert isinstance(pipe.plan_motion(request_), MotionPlan)
    assert worker_pid(pipe) not in (None, pid)
    assert time.perf_counter() - start < 30


def test_an_exception_inside_the_worker_is_a_stage_failure_and_a_fresh_worker_follows(
    pipe: Pipeline, request_: MotionRequest
) -> None:
    pipe.plan_motion(request_)
    first = worker_pid(pipe)
    # three joints for a seven-joint arm: pybullet raises its own untyped error in the worker
    broken = replace(request_, start_q=request_.start_q[:3])
    with pytest.raises(StageFailed) as caught:
        pipe.plan_motion(broken)
    assert "pybullet.error" in caught.value.message and "Traceback" in caught.value.message
    assert_no_worker(pipe)
    assert isinstance(pipe.plan_motion(request_), MotionPlan)
    assert worker_pid(pipe) != first


def test_close_between_plans_stops_the_worker_politely(
    pipe: Pipeline, request_: MotionRequest
) -> None:
    pipe.plan_motion(request_)
    pid = worker_pid(pipe)
    pipe.close()
    assert_no_worker(pipe)
    assert not os.path.exists(f"/proc/{pid}")


def test_a_worker_whose_parent_was_killed_exits_by_itself() -> None:
    parent = subprocess.Popen(
        [sys.executable, "-c", PARENT_SCRIPT], stdout=subprocess.PIPE, text=True
    )
    try:
        assert parent.stdout is not None
        assert parent.stdout.readline().strip() == "planning"
        time.sleep(0.5)  # the worker is up and planning
        assert workers_of(parent.pid), "the parent's worker never started"
    finally:
        parent.kill()
        parent.wait()
    deadline = time.monotonic() + 5
    while workers_of(parent.pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not workers_of(parent.pid), workers_of(parent.pid)


PARENT_SCRIPT = textwrap.dedent(
    """
    import sys, threading, time
    sys.path.insert(0, {here!r})
    from test_planner_processes import take_the_spray
    from nlmanip.pipeline import Pipeline
    pipe = Pipeline()
    request = take_the_spray(pipe)
    threading.Thread(target=pipe.plan_motion, args=(request,), daemon=True).start()
    print("planning", flush=True)
    time.sleep(60)
    """
).format(here=os.path.dirname(__file__))


def test_threads_asking_for_the_planner_at_once_get_one_planner(pipe: Pipeline) -> None:
    """The app plans on a worker thread while the main thread may ask too: a second planner
    built in that race started a worker nobody closed (a zombie, and "never started")."""
    got: list[object] = []
    threads = [threading.Thread(target=lambda: got.append(pipe.motion_planner)) for _ in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(got) == 8 and all(p is got[0] for p in got)


def test_a_prestarted_worker_is_the_one_that_plans() -> None:
    """`nlmanip_prestart` starts the worker before the pipeline exists; the planner built
    later adopts that very process (it has been booting meanwhile) and plans in it."""
    from nlmanip.config import Settings
    from nlmanip.plugins import prestart

    before = {p.pid for p in left_behind()}
    prestart(Settings.load())
    early = workers_of(os.getpid())
    assert len(early) == 1, early
    pipe = Pipeline()
    try:
        plan = pipe.plan_motion(take_the_spray(pipe))
        assert plan.steps
        assert worker_pid(pipe) == early[0].pid
    finally:
        pipe.close()
    left = [p for p in wait_until_none_left() if p.pid not in before]
    assert not left, f"left behind: {left}"


PRESTART_ONLY = textwrap.dedent(
    """
    import os, sys
    sys.path.insert(0, {here!r})
    from proc_scan import workers_of
    from nlmanip.config import Settings
    from nlmanip.plugins import prestart
    prestart(Settings.load())
    print(workers_of(os.getpid())[0].pid, flush=True)
    """
).format(here=os.path.dirname(__file__))


def test_a_command_that_never_plans_leaves_no_prestarted_worker_behind() -> None:
    """A plan command that fails before planning (bad text) exits with its prestarted worker
    stopped on the way out, not left booting."""
    done = subprocess.run(
        [sys.executable, "-c", PRESTART_ONLY], capture_output=True, text=True, timeout=60
    )
    assert done.returncode == 0, done.stderr
    pid = int(done.stdout.strip())
    # stopped and reaped on the way out: not merely exiting later, orphaned (that takes a
    # second, `PARENT_CHECK_S`)
    assert not os.path.exists(f"/proc/{pid}")
