"""Shared fixtures: one real pipeline per session (WordNet lexicon loaded once)."""

from __future__ import annotations

import pytest

from nlmanip.pipeline import Pipeline


@pytest.fixture(scope="session")
def pipeline() -> Pipeline:
    return Pipeline()


@pytest.fixture(scope="session")
def parse(pipeline: Pipeline):  # type: ignore[no-untyped-def]
    return pipeline.parse


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "slow: real pybullet/OMPL integration runs")
