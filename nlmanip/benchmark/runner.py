"""`run_bench`: the stages asked for, in order, into one `BenchReport`."""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from nlmanip.benchmark import stages as stage_timing
from nlmanip.benchmark.executors import EXECUTORS, make_executor
from nlmanip.benchmark.layouts import LayoutGenerator
from nlmanip.benchmark.planning import PLANNERS, PlanningBench, PlanningRun
from nlmanip.benchmark.stages import TimedCall
from nlmanip.benchmark.workload import corpus_texts, layouts
from nlmanip.errors import NlmanipError

if TYPE_CHECKING:
    from nlmanip.pipeline import Pipeline

#: The benchmark's stages, in the order they run.
BENCH_STAGES = ("language", "grounding", "grasp", "planning")
#: Enough layouts to compare planners, few enough that a typo does not run for a day.
MAX_LAYOUTS = 10_000


class BenchOptionError(NlmanipError):
    """A benchmark option out of range or unknown (the message says what is allowed)."""


def parse_stages(text: str) -> tuple[str, ...]:
    """`language,planning` → the stages in benchmark order; unknown or no names refused."""
    names = [s.strip() for s in text.split(",") if s.strip()]
    unknown = [s for s in names if s not in BENCH_STAGES]
    if unknown or not names:
        raise BenchOptionError(
            f"unknown stage {', '.join(unknown) or '(none given)'}; "
            f"stages: {','.join(BENCH_STAGES)}"
        )
    return tuple(s for s in BENCH_STAGES if s in names)


@dataclass(frozen=True)
class BenchOptions:
    layouts: int = 50
    seed: int = 0
    stages: tuple[str, ...] = BENCH_STAGES
    physics: bool = False
    executor: str = "local"
    scene: str = "tabletop"
    planners: tuple[str, ...] = PLANNERS
    margin_m: float = 0.04
    rounds: int = 3

    def __post_init__(self) -> None:
        if not 1 <= self.layouts <= MAX_LAYOUTS:
            raise BenchOptionError(f"layouts must be 1 to {MAX_LAYOUTS}, not {self.layouts}")
        if self.seed < 0:
            raise BenchOptionError(f"the seed must be zero or positive, not {self.seed}")
        parse_stages(",".join(self.stages) or ",")
        if self.executor not in EXECUTORS:
            raise BenchOptionError(
                f"there is no executor {self.executor!r}; executors: {', '.join(EXECUTORS)}"
            )
        if not self.planners:
            raise BenchOptionError("name at least one planner")
        if not 0 <= self.margin_m <= 0.2:
            raise BenchOptionError(f"the margin must be 0 to 0.2 m, not {self.margin_m}")
        if self.rounds < 1:
            raise BenchOptionError(f"rounds must be at least 1, not {self.rounds}")


@dataclass(frozen=True)
class BenchReport:
    """Every measurement of one benchmark run; `stage_wall_s` is each stage's total time."""

    options: BenchOptions
    language: tuple[TimedCall, ...] = ()
    grounding: tuple[TimedCall, ...] = ()
    grasp: tuple[TimedCall, ...] = ()
    planning: tuple[PlanningRun, ...] = ()
    stage_wall_s: Mapping[str, float] = field(default_factory=dict)


def run_bench(options: BenchOptions, progress: Callable[[str], None] | None = None) -> BenchReport:
    from nlmanip.pipeline import Pipeline

    say = progress or (lambda _line: None)
    # the executor first: a missing Ray is reported before minutes of other stages
    executor = make_executor(options.executor)
    pipe = Pipeline()
    results: dict[str, tuple[TimedCall, ...]] = {}
    planning: tuple[PlanningRun, ...] = ()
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
                planning = tuple(_planning(pipe, options, say))
            wall[stage] = time.perf_counter() - start
    finally:
        executor.close()
        pipe.close()
    return BenchReport(
        options,
        results.get("language", ()),
        results.get("grounding", ()),
        results.get("grasp", ()),
        planning,
        wall,
    )


def _planning(
    pipe: Pipeline, options: BenchOptions, say: Callable[[str], None]
) -> list[PlanningRun]:
    base = pipe.scene(options.scene)
    generator = LayoutGenerator.of(base, margin_m=options.margin_m)
    cases = layouts(generator, options.seed, options.layouts)
    bench = PlanningBench(pipe, options.planners)
    try:
        say(f"warming the planners: {', '.join(options.planners)}")
        bench.warm(base)
        return bench.run(cases, options.physics, say)
    finally:
        bench.close()
