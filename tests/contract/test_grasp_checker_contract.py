"""Every registered grasp checker: a grasp that holds is said to hold, the same grasp on an
object twenty times heavier is refused with a reason, and a verdict is the same twice (the
second time from the cache) — real physics, no stand-ins."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from nlmanip.config import Settings
from nlmanip.geometry import rotation_matrix
from nlmanip.objectdb.catalog import ObjectCatalog
from nlmanip.pipeline import Pipeline
from nlmanip.stages.grasp import Grasp
from nlmanip.stages.grasp_check import GraspCheckContext, GraspChecker

pytestmark = pytest.mark.slow
_PIPELINE = Pipeline()
CHECKERS = _PIPELINE.registry.names("grasp_checker")


@pytest.fixture(scope="module")
def mug_grasp() -> Grasp:
    """A side pick of the mug from the robot's side, its rim (E) untouched."""
    return _PIPELINE.plan_grasp("mug", "pick", approach_object=np.array([[1.0, 0.0, 0.0]]))


def _down(grasp: Grasp) -> tuple[float, float, float]:
    """Gravity in the hand frame with the mug standing upright."""
    d = rotation_matrix(grasp.hand_pose_object.orientation).T @ np.array([0.0, 0.0, -1.0])
    return (float(d[0]), float(d[1]), float(d[2]))


def _checker(name: str, cache: Path) -> GraspChecker:
    return _PIPELINE.registry.build_grasp_checker(name, GraspCheckContext(cache_dir=cache))


@pytest.mark.parametrize("name", CHECKERS)
def test_a_firm_grasp_holds_and_the_verdict_is_repeatable(
    name: str, mug_grasp: Grasp, tmp_path: Path
) -> None:
    checker = _checker(name, tmp_path)
    mug = _PIPELINE.catalog.get("mug")
    first = checker.check(mug_grasp, mug, _PIPELINE.hand(), _down(mug_grasp))
    assert first.holds and first.why is None, first
    assert first.trials >= 3 and 0.0 <= first.slip_m < 0.05 and first.simulated_s > 0.5
    again = _checker(name, tmp_path).check(mug_grasp, mug, _PIPELINE.hand(), _down(mug_grasp))
    assert (again.holds, again.slip_m, again.why) == (first.holds, first.slip_m, first.why)
    checker.close()


@pytest.mark.parametrize("name", CHECKERS)
def test_the_same_grasp_on_a_mug_twenty_times_heavier_slips(
    name: str, mug_grasp: Grasp, tmp_path: Path
) -> None:
    db = tmp_path / "db"
    shutil.copytree(Settings.load().paths.objectdb / "mug", db / "mug")
    urdf = db / "mug" / "object.urdf"
    text = urdf.read_text()
    mass = float(re.search(r'<mass value="([0-9.]+)"', text).group(1))  # type: ignore[union-attr]
    urdf.write_text(text.replace(f'<mass value="{mass:.4f}"', f'<mass value="{20 * mass:.4f}"'))
    assert f"{20 * mass:.4f}" in urdf.read_text()
    heavy = ObjectCatalog.load(db).get("mug")
    verdict = _checker(name, tmp_path).check(mug_grasp, heavy, _PIPELINE.hand(), _down(mug_grasp))
    assert not verdict.holds
    assert verdict.why is not None and ("slipped" in verdict.why or "fell out" in verdict.why)
