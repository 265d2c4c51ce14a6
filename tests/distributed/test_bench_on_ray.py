"""The bench on a real local Ray: two workers, two layouts with physics, one worker killed.

The runs must come back exactly as `--executor local` gives them (same plans, to the digest,
and the same physics outcomes), although a worker was killed with SIGKILL before its first
run finished and that run went to the other worker; afterwards no Ray process and no motion
worker of theirs is left. Ctrl+C on the command stops the batch the same clean way.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys

import pytest
from ray_processes import RAY_PROCESSES, left_running, processes

from nlmanip.benchmark.executors import LocalExecutor
from nlmanip.benchmark.layouts import LayoutGenerator
from nlmanip.benchmark.options import BenchOptions
from nlmanip.benchmark.planning import PlanningRun
from nlmanip.benchmark.ray_runs import run_on_ray
from nlmanip.benchmark.workload import layouts
from nlmanip.pipeline import Pipeline
from nlmanip.ray_cluster import RayCluster

pytestmark = pytest.mark.slow


def _outcome(run: PlanningRun) -> tuple[object, ...]:
    return (
        run.layout,
        run.planner,
        run.planned,
        run.stage,
        run.exit_status,
        run.error_type,
        run.plan_digest,
        run.physics_success,
        run.physics_first_success,
        run.attempts,
        round(run.simulated_s, 6),
    )


def test_two_ray_workers_give_the_local_runs_though_one_is_killed(pipeline: Pipeline) -> None:
    options = BenchOptions(layouts=2, seed=3, stages=("planning",), physics=True)
    generator = LayoutGenerator.of(pipeline.scene(options.scene), margin_m=options.margin_m)
    cases = layouts(generator, options.seed, options.layouts)
    local = LocalExecutor().plan(pipeline, options, cases, lambda _line: None)

    before = set(processes(*RAY_PROCESSES, "nlmanip_motion_ompl"))
    killed: list[int] = []

    def kill_one(pids: list[int]) -> None:
        # the first worker dies before it can answer the run it is about to be given
        os.kill(pids[0], signal.SIGKILL)
        killed.append(pids[0])

    lines: list[str] = []
    with RayCluster(cpus=2) as cluster:
        done = run_on_ray(
            cluster, pipeline.settings, options, cases, lines.append, 2, on_started=kill_one
        )
        started = set(processes(*RAY_PROCESSES, "nlmanip_motion_ompl")) - before
    assert done.workers == 2 and killed
    assert done.lost == 1, lines
    assert any("died" in line and "retrying" in line for line in lines), lines
    assert [_outcome(r) for r in done.runs] == [_outcome(r) for r in local.runs]
    # the workers read the grasps the local run planned (the store is on disk, not per process)
    assert sum(r.grasps_reused for r in done.runs if r.planned) > 0
    assert started and not left_running(started)


@pytest.mark.parametrize(("stop", "status"), [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_ctrl_c_or_kill_stops_a_ray_bench_and_leaves_no_ray_process(
    stop: signal.Signals, status: int
) -> None:
    """Ctrl+C, or SIGTERM (`kill`, a batch system's time limit): the CLI's own exit status,
    and nothing left running."""
    before = set(processes(*RAY_PROCESSES, "nlmanip_motion_ompl"))
    command = [sys.executable, "-m", "nlmanip", "bench", "--executor", "ray", "--workers", "2"]
    command += ["--stages", "planning", "--layouts", "4", "--physics"]
    bench = subprocess.Popen(command, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
    assert bench.stderr is not None
    try:
        for line in bench.stderr:  # interrupted while the workers plan and simulate
            if line.startswith("layout"):
                break
        during = set(processes(*RAY_PROCESSES, "nlmanip_motion_ompl")) - before
        bench.send_signal(stop)
        ended = bench.wait(timeout=60)
    finally:
        if bench.poll() is None:
            bench.kill()
    assert ended == status  # 'interrupted' / 'terminated', not a traceback
    assert during and not left_running(during)
