"""Grounding benchmarks (`make bench`). Target: grounding + 100 goal samples ≤ 50 ms median."""

from __future__ import annotations

import numpy as np
import pytest

from nlmanip.grounding.resolver import Grounder
from nlmanip.pipeline import Pipeline


@pytest.fixture(scope="module")
def pipe() -> Pipeline:
    p = Pipeline()
    p.ground("put the spray on top of the tray", "tabletop")  # warm: lexicon, clouds, extents
    return p


@pytest.mark.parametrize(
    "text",
    [
        "put the spray on top of the tray",
        "Take the mug that is behind the plate and put it on the tray",
        "put the drill to the right of the spray",
    ],
)
def test_ground_and_sample_goals(benchmark, pipe: Pipeline, text: str) -> None:  # type: ignore[no-untyped-def]
    """Grounding plus 100 goal samples, given the parsed clauses and the loaded scene."""
    scene = pipe.scene("tabletop")
    parsed = pipe.parse(text)

    def run() -> None:
        g = Grounder(scene, pipe.spatial, similarity=pipe.parser.noun_similarity)
        grounding = g.ground(parsed.clauses)
        rng = np.random.default_rng(0)
        for clause, grounded in zip(parsed.clauses, grounding, strict=True):
            g.goals(clause, grounded, rng)

    benchmark(run)


def test_whole_ground_call(benchmark, pipe: Pipeline) -> None:  # type: ignore[no-untyped-def]
    """Parse + scene load + grounding + goals, as `Pipeline.ground` does it."""
    benchmark(pipe.ground, "put the spray on top of the tray", "tabletop")
