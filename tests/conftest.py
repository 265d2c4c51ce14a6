"""Shared fixtures: one real pipeline per session (WordNet lexicon loaded once)."""

from __future__ import annotations

from pathlib import Path

import pytest

from nlmanip.pipeline import Pipeline

REPO = Path(__file__).resolve().parent.parent
SHARED_EVAL = REPO.parent / "shared" / "eval"
#: The gold corpora ship with the project too, so a clean clone can test against them.
EVAL = REPO / "tests" / "data" / "eval"


@pytest.fixture(scope="session")
def pipeline() -> Pipeline:
    return Pipeline()


@pytest.fixture(scope="session")
def parse(pipeline: Pipeline):  # type: ignore[no-untyped-def]
    return pipeline.parse


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "slow: real pybullet/OMPL integration runs")
