"""Where the bench's batches run: in this process, or spread over a Ray cluster.

Both executors run the same code on the same inputs — the language batch (`parse`) and the
planning runs (`plan`: grounding, both planners, physics) — so a seed gives the same plans and
outcomes with either. Ray is the optional extra `nlmanip[ray]`, imported only when asked for
(`nlmanip.ray_cluster`: the address, the loopback-only local Ray, the shutdown).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

from nlmanip.benchmark.options import EXECUTORS, BenchOptions
from nlmanip.benchmark.stages import TimedCall, parse_batch
from nlmanip.config import Settings
from nlmanip.errors import NlmanipError

if TYPE_CHECKING:
    from nlmanip.benchmark.planning import PlanningRun
    from nlmanip.benchmark.workload import Layout
    from nlmanip.pipeline import Pipeline
    from nlmanip.ray_cluster import RayCluster


@dataclass(frozen=True)
class PlannedBatch:
    """The planning runs in report order, how many workers ran them, and how many runs
    were lost with a dead worker (each retried once, then reported as failed)."""

    runs: tuple[PlanningRun, ...]
    workers: int = 1
    lost: int = 0


class Executor(Protocol):
    name: str

    @property
    def size(self) -> int:
        """How many workers run a batch."""
        ...

    def parse(self, pipe: Pipeline, texts: Sequence[str]) -> list[TimedCall]: ...

    def plan(
        self,
        pipe: Pipeline,
        options: BenchOptions,
        cases: Sequence[Layout],
        say: Callable[[str], None],
    ) -> PlannedBatch: ...

    def close(self) -> None: ...


class LocalExecutor:
    """Everything in this process, one run after another, with the caller's pipeline."""

    name = "local"
    size = 1

    def parse(self, pipe: Pipeline, texts: Sequence[str]) -> list[TimedCall]:
        return parse_batch(texts, pipe)

    def plan(
        self,
        pipe: Pipeline,
        options: BenchOptions,
        cases: Sequence[Layout],
        say: Callable[[str], None],
    ) -> PlannedBatch:
        from nlmanip.benchmark.planning import PlanningBench

        bench = PlanningBench(pipe, options.planners, options.attempts)
        try:
            say(f"warming the planners: {', '.join(options.planners)}")
            base = pipe.scene(options.scene)
            bench.warm(base)
            return PlannedBatch(tuple(bench.run(cases, options.physics, say)))
        finally:
            bench.close()

    def close(self) -> None:
        pass


class RayExecutor:
    """The language batch as one Ray task per CPU of the cluster, each in its own warm
    pipeline; the planning runs on warm Ray actors (`nlmanip.benchmark.ray_runs`)."""

    name = "ray"

    def __init__(self, address: str | None = None, workers: int | None = None) -> None:
        from nlmanip.ray_cluster import RayCluster

        self.workers = workers
        self.cluster: RayCluster = RayCluster(address, cpus=workers).__enter__()
        # read now: the cluster is gone once the batch is done and the report is made
        self._size = workers or self.cluster.cpus()

    @property
    def size(self) -> int:
        return self._size

    def parse(self, pipe: Pipeline, texts: Sequence[str]) -> list[TimedCall]:
        return self.cluster.map_chunks(_parse_chunk, texts, pipe.settings, chunks=self.size)

    def plan(
        self,
        pipe: Pipeline,
        options: BenchOptions,
        cases: Sequence[Layout],
        say: Callable[[str], None],
    ) -> PlannedBatch:
        from nlmanip.benchmark.ray_runs import run_on_ray

        return run_on_ray(self.cluster, pipe.settings, options, cases, say, self.workers)

    def close(self) -> None:
        self.cluster.close()


def _parse_chunk(texts: Sequence[str], settings: Settings) -> list[TimedCall]:
    """A Ray task: the driver's settings (absolute paths), a pipeline of its own, warm."""
    from nlmanip.pipeline import Pipeline

    return parse_batch(texts, Pipeline(settings))


def make_executor(options: BenchOptions) -> Executor:
    """The executor `options` name (`EXECUTORS`); `ResourceMissing` if Ray is not installed."""
    if options.executor == "local":
        return LocalExecutor()
    if options.executor == "ray":
        return RayExecutor(options.address, options.workers)
    raise NlmanipError(
        f"there is no executor {options.executor!r}; executors: {', '.join(EXECUTORS)}"
    )
