"""Timing the stages before motion: language, grounding and grasp, each call on its own.

A call that raises a typed error is timed and recorded with the error, not dropped: a parser
that fails fast on half the corpus must not look fast.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial
from typing import TYPE_CHECKING

from nlmanip.benchmark.workload import PAPER_INSTRUCTIONS
from nlmanip.errors import NlmanipError

if TYPE_CHECKING:
    from nlmanip.pipeline import Pipeline

#: The grasps the grasp benchmark plans: a pick and a use grasp of each paper tool.
GRASPS = (("spray_bottle", "pick"), ("spray_bottle", "use"), ("drill", "pick"), ("drill", "use"))


@dataclass(frozen=True)
class TimedCall:
    """One timed call: what it was, how long it took [s], and its typed error if it failed."""

    label: str
    elapsed_s: float
    error_type: str | None = None
    error_message: str | None = None

    @property
    def ok(self) -> bool:
        return self.error_type is None


def timed(label: str, call: Callable[[], object]) -> TimedCall:
    start = time.perf_counter()
    try:
        call()
    except NlmanipError as exc:
        return TimedCall(label, time.perf_counter() - start, type(exc).__name__, exc.message)
    return TimedCall(label, time.perf_counter() - start)


def parse_batch(texts: Sequence[str], pipe: Pipeline) -> list[TimedCall]:
    """Parse each text once, the parser warm (lexicon loaded before the first timing)."""
    warm(pipe)
    return [timed(text, partial(pipe.parse, text)) for text in texts]


def grounding(pipe: Pipeline, scene: str = "tabletop", rounds: int = 3) -> list[TimedCall]:
    """Ground (parse, ground, sample goals) each paper instruction `rounds` times."""
    warm(pipe)
    world = pipe.scene(scene)
    return [
        timed(text, partial(pipe.ground, text, world, seed=r))
        for r in range(rounds)
        for text in PAPER_INSTRUCTIONS
    ]


def grasps(pipe: Pipeline, rounds: int = 3) -> list[TimedCall]:
    """Plan each of `GRASPS` with seeds 0 … rounds-1 (stages `regions` and `grasp`)."""
    warm(pipe)
    return [
        timed(f"{name} {task}", partial(pipe.plan_grasp, name, task, seed=r))
        for r in range(rounds)
        for name, task in GRASPS
    ]


def warm(pipe: Pipeline) -> None:
    """Load the parser's lexicon and the object database before anything is timed."""
    pipe.parse(PAPER_INSTRUCTIONS[0])
