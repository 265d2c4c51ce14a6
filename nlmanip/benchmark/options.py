"""The benchmark's options, checked when they are made: light to import, so `nlmanip --help`
and every other sub-command start without loading the benchmark itself."""

from __future__ import annotations

from dataclasses import dataclass

from nlmanip.config import DEFAULT_ATTEMPTS
from nlmanip.errors import NlmanipError

#: Where the bench's batches run (`nlmanip.benchmark.executors`).
EXECUTORS = ("local", "ray")
#: The motion planners compared, in report order.
PLANNERS = ("integrated", "decoupled")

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
    attempts: int = DEFAULT_ATTEMPTS
    #: With the ray executor: the cluster to join (else `RAY_ADDRESS`, else a local Ray) and
    #: how many workers run the planning runs (default one per CPU of the cluster).
    address: str | None = None
    workers: int | None = None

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
        if self.workers is not None and self.workers < 1:
            raise BenchOptionError(f"workers must be at least 1, not {self.workers}")
        if self.executor != "ray" and (self.workers is not None or self.address):
            raise BenchOptionError("--workers and --address go with --executor ray")
        if self.attempts < 1:
            raise BenchOptionError(f"attempts must be at least 1, not {self.attempts}")
