"""The pybullet grasp checker closing the hand on an object that stands on its support, free
under gravity, as the executor's hand closes on an object on the table — real physics."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from nlmanip_sim_pybullet.grasp_check import PybulletGraspChecker

from nlmanip.geometry import Pose, rotation_matrix
from nlmanip.pipeline import Pipeline
from nlmanip.stages.grasp import Grasp, SupportPlane
from nlmanip.stages.grasp_check import GraspCheckContext

pytestmark = pytest.mark.slow
_PIPELINE = Pipeline()


@pytest.fixture(scope="module")
def mug_grasp() -> Grasp:
    """A side pick of the mug standing on a table, from the robot's side."""
    return _PIPELINE.plan_grasp(
        "mug",
        "pick",
        approach_object=np.array([[1.0, 0.0, 0.0]]),
        support=SupportPlane.under(Pose((0.0, 0.0, 0.0))),
    )


def _down(grasp: Grasp) -> tuple[float, float, float]:
    d = rotation_matrix(grasp.hand_pose_object.orientation).T @ np.array([0.0, 0.0, -1.0])
    return (float(d[0]), float(d[1]), float(d[2]))


def _check(grasp: Grasp, cache: Path, support: SupportPlane | None):  # type: ignore[no-untyped-def]
    checker = PybulletGraspChecker(GraspCheckContext(cache_dir=cache))
    try:
        return checker.check(
            grasp, _PIPELINE.catalog.get("mug"), _PIPELINE.hand(), _down(grasp), support
        )
    finally:
        checker.close()


def test_a_mug_standing_on_its_table_is_picked_up(mug_grasp: Grasp, tmp_path: Path) -> None:
    held_in_place = _check(mug_grasp, tmp_path, None)
    standing = _check(mug_grasp, tmp_path, SupportPlane.under(Pose((0.0, 0.0, 0.0))))
    assert held_in_place.holds and standing.holds, (held_in_place, standing)
    # a verdict of its own (not the held-in-place one read back), with the settling and the
    # table sinking away simulated on top of the same closing and loads
    assert not standing.cached
    assert standing.simulated_s > held_in_place.simulated_s + 0.3
    assert standing.slip_m < 0.05


def test_a_support_far_below_leaves_the_fingers_closing_on_air(
    mug_grasp: Grasp, tmp_path: Path
) -> None:
    """The object stands where the support says, under gravity, when the fingers close: 15 cm
    below the grasp, it has fallen out of the open hand by then. Held in place (no support)
    the same grasp holds."""
    low = SupportPlane.under(Pose((0.0, 0.0, 0.0)), height_m=-0.15)
    verdict = _check(mug_grasp, tmp_path, low)
    assert not verdict.holds
    assert verdict.why == "the fingers closed on it standing without holding it"


def test_a_grasp_on_an_area_the_task_forbids_is_refused(mug_grasp: Grasp, tmp_path: Path) -> None:
    """The checker fails a grasp for a forbidden touch as the judge fails a run: the same
    mug grasp that holds (above) is refused once every point of the mug is labelled E, and
    says which part of the hand touched it."""
    from dataclasses import replace

    from nlmanip.objectdb.ply import LABEL_E, LabelledCloud, read_ply, write_ply

    entry = _PIPELINE.catalog.get("mug")
    cloud = read_ply(entry.require_cloud())
    all_e = LabelledCloud(
        cloud.points_object, cloud.normals_object, np.full(len(cloud), LABEL_E, np.uint8)
    )
    write_ply(tmp_path / "cloud.ply", all_e)
    forbidden = replace(entry, cloud_path=tmp_path / "cloud.ply", geometry_hash="all-E")
    checker = PybulletGraspChecker(GraspCheckContext(cache_dir=tmp_path))
    try:
        verdict = checker.check(
            mug_grasp, forbidden, _PIPELINE.hand(), _down(mug_grasp),
            SupportPlane.under(Pose((0.0, 0.0, 0.0))),
        )  # fmt: skip
    finally:
        checker.close()
    assert not verdict.holds
    assert verdict.why is not None and verdict.why.endswith("touched E as the hand closed")
