"""`run_bench`: the stages asked for, in order, into one `BenchReport`."""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from nlmanip.benchmark import stages as stage_timing
from nlmanip.benchmark.executors import Executor, PlannedBatch, make_executor
from nlmanip.benchmark.layouts import LayoutGenerator
from nlmanip.benchmark.options import (
    BenchOptions,
)
from nlmanip.benchmark.planning import PlanningRun
from nlmanip.benchmark.stages import TimedCall
from nlmanip.benchmark.workload import corpus_texts, layouts

if TYPE_CHECKING:
    from nlmanip.pipeline import Pipeline


@dataclass(frozen=True)
class BenchReport:
    """Every measurement of one benchmark run; `stage_wall_s` is each stage's total time."""

    options: BenchOptions
    language: tuple[TimedCall, ...] = ()
    grounding: tuple[TimedCall, ...] = ()
    grasp: tuple[TimedCall, ...] = ()
    planning: tuple[PlanningRun, ...] = ()
    stage_wall_s: Mapping[str, float] = field(default_factory=dict)
    #: How many workers ran the planning runs, and how many runs a dead worker lost.
    workers: int = 1
    lost_runs: int = 0


def run_bench(options: BenchOptions, progress: Callable[[str], None] | None = None) -> BenchReport:
    from nlmanip.pipeline import Pipeline

    say = progress or (lambda _line: None)
    # the executor first: a missing Ray is reported before minutes of other stages
    executor = make_executor(options)
    pipe = Pipeline()
    results: dict[str, tuple[TimedCall, ...]] = {}
    planning = PlannedBatch(())
    wall: dict[str, float] = {}
    try:
        for stage in options.stages:
            start = time.perf_counter()
            say(f"benchmarking {stage}")
            if stage == "language":
                results[stage] = tuple(executor.parse(pipe, corpus_texts()))
            elif stage == "grounding":
                results[stage] = tuple(stage_timing.grounding(pipe, options.scene, options.rounds))
            elif stage == "grasp":
                results[stage] = tuple(stage_timing.grasps(pipe, options.rounds))
            else:
                planning = _planning(pipe, executor, options, say)
            wall[stage] = time.perf_counter() - start
    finally:
        executor.close()
        pipe.close()
    return BenchReport(
        options,
        results.get("language", ()),
        results.get("grounding", ()),
        results.get("grasp", ()),
        planning.runs,
        wall,
        planning.workers if planning.runs else executor.size,
        planning.lost,
    )


def _planning(
    pipe: Pipeline, executor: Executor, options: BenchOptions, say: Callable[[str], None]
) -> PlannedBatch:
    generator = LayoutGenerator.of(pipe.scene(options.scene), margin_m=options.margin_m)
    return executor.plan(pipe, options, layouts(generator, options.seed, options.layouts), say)
