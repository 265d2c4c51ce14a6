"""A private copy of the object database per test, so workflow tests never touch the real one."""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest

from nlmanip.config import Settings
from nlmanip.pipeline import Pipeline

REAL_DB = Settings.load(environ={}).paths.objectdb


@pytest.fixture
def db(tmp_path: Path) -> Path:
    copy = tmp_path / "objectdb"
    shutil.copytree(REAL_DB, copy, ignore=shutil.ignore_patterns("scenes", "robots"))
    return copy


@pytest.fixture
def pipe(db: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[Pipeline]:
    monkeypatch.setenv("NLMANIP_OBJECTDB", str(db))
    yield Pipeline()
