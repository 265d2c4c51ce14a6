"""LCCP on synthetic shapes with known answers, and on the shipped objects against truth."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from nlmanip_clusterer_lccp.clusterer import LccpClusterer
from nlmanip_clusterer_lccp.lccp import LccpParameters, _merge_small, lccp
from nlmanip_clusterer_lccp.supervoxels import Supervoxels, supervoxels

from nlmanip.objectdb.geometry.mesh import box, cylinder
from nlmanip.objectdb.geometry.sampling import sample_surface
from nlmanip.objectdb.ply import LabelledCloud
from nlmanip.objectdb.truth import quality_table
from nlmanip.pipeline import Pipeline
from nlmanip.stages.labels import ClustererContext


def _cloud(parts: list, n: int = 3000) -> LabelledCloud:  # type: ignore[type-arg]
    s = sample_surface(parts, n, seed=0)
    return LabelledCloud(s.points, s.normals, np.zeros(len(s.points), np.uint8))


@pytest.fixture(scope="module")
def clusterer() -> LccpClusterer:
    return LccpClusterer(ClustererContext(Path("/tmp")))


def test_a_convex_box_is_one_segment(clusterer: LccpClusterer) -> None:
    seg = clusterer.segment(_cloud([box((0.1, 0.08, 0.06))]), "passive")
    assert len(seg.segments) == 1


def test_a_concave_junction_separates_two_parts(clusterer: LccpClusterer) -> None:
    # a handle standing out of a block: the junction is concave all round
    parts = [box((0.12, 0.1, 0.04), (0, 0, 0.02)), cylinder(0.012, 0.1, "z", (0, 0, 0.09), 24)]
    cloud = _cloud(parts)
    seg = clusterer.segment(cloud, "passive")
    on_handle = cloud.points_object[:, 2] > 0.05
    handle_segments = set(seg.segment_of_point[on_handle].tolist())
    block_segments = set(seg.segment_of_point[cloud.points_object[:, 2] < 0.035].tolist())
    assert handle_segments.isdisjoint(block_segments)


def test_supervoxels_cover_every_point_and_link_neighbours() -> None:
    cloud = _cloud([box((0.1, 0.1, 0.1))], 2000)
    sv = supervoxels(cloud.points_object, cloud.normals_object, 0.006, 0.02)
    assert sv.label_of_point.min() == 0 and len(sv) == sv.label_of_point.max() + 1
    assert sv.sizes.sum() == len(cloud) and (sv.edges[:, 0] < sv.edges[:, 1]).all()
    assert np.allclose(np.linalg.norm(sv.normals, axis=1), 1.0)


def test_isolated_small_blobs_are_merged_not_left_alone() -> None:
    """PCL issue #1459: a small segment with no neighbour must still be merged."""
    sv = Supervoxels(
        label_of_point=np.arange(3),
        centroids=np.array([[0, 0, 0], [0.01, 0, 0], [0.5, 0, 0]], float),
        normals=np.tile([0.0, 0.0, 1.0], (3, 1)),
        sizes=np.array([100, 100, 5]),
        edges=np.array([[0, 1]]),
    )
    merged = _merge_small(np.array([0, 1, 2]), sv, min_points=20)
    assert len(set(merged.tolist())) == 2 and merged[2] in (merged[0], merged[1])


def test_k_convexity_and_parameters_change_the_result() -> None:
    cloud = _cloud(
        [box((0.12, 0.1, 0.04), (0, 0, 0.02)), cylinder(0.012, 0.1, "z", (0, 0, 0.09), 24)]
    )
    sv = supervoxels(cloud.points_object, cloud.normals_object, 0.006, 0.015)
    loose = lccp(sv, LccpParameters(concavity_tolerance_deg=180, k_factor=0), 0.006, 0.015)
    strict = lccp(sv, LccpParameters(), 0.006, 0.015)
    assert len(set(loose.segment_of_supervoxel.tolist())) <= len(
        set(strict.segment_of_supervoxel.tolist())
    )


def test_clustering_is_deterministic(clusterer: LccpClusterer) -> None:
    cloud = _cloud([box((0.12, 0.1, 0.04)), cylinder(0.012, 0.1, "z", (0, 0, 0.07), 24)])
    a, b = clusterer.segment(cloud, "tool"), clusterer.segment(cloud, "tool")
    assert np.array_equal(a.segment_of_point, b.segment_of_point) and a.segments == b.segments


@pytest.fixture(scope="module")
def table() -> list[dict]:  # type: ignore[type-arg]
    return quality_table(Pipeline())


def test_raw_lccp_with_refinement_meets_the_iou_targets(table: list[dict]) -> None:  # type: ignore[type-arg]
    used = [r for r in table if r["kind"] in ("tool", "device")]
    assert {r["object"] for r in used} >= {"spray_bottle", "drill", "knife", "screwdriver", "spoon"}
    assert np.mean([r["raw"].get("iou_E", 0.0) for r in used]) >= 0.8
    devices = [r for r in used if r["kind"] == "device"]
    assert np.mean([r["raw"].get("iou_A", 0.0) for r in devices]) >= 0.6


def test_shipped_labels_agree_with_the_truth(table: list[dict]) -> None:  # type: ignore[type-arg]
    assert len(table) >= 12
    for row in table:
        assert row["validated"], row["object"]
        assert row["shipped_agreement"] >= 0.95, row
