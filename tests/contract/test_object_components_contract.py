"""The clusterer, hand and grasp-planner interface contracts, run against every registered one.

Types, the object frame and metres, determinism under a seed and typed errors on bad input —
not the built-ins' segmentation or grasp quality.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import cKDTree

from nlmanip.errors import DegenerateCloud, NlmanipError, UnknownKind, UnknownTask
from nlmanip.objectdb.ply import LabelledCloud, read_ply
from nlmanip.pipeline import Pipeline
from nlmanip.stages.grasp import Grasp, GraspPlanner, GraspRequest
from nlmanip.stages.hand import Hand, HandModel
from nlmanip.stages.labels import AREA_LABELS, Clusterer, ClustererContext, Segmentation

_PIPELINE = Pipeline()
CLUSTERERS = _PIPELINE.registry.names("clusterer")
HANDS = _PIPELINE.registry.names("hand")
PLANNERS = _PIPELINE.registry.names("grasp")


def _cloud(points: np.ndarray, normals: np.ndarray | None = None) -> LabelledCloud:
    normals = np.tile([0.0, 0.0, 1.0], (len(points), 1)) if normals is None else normals
    return LabelledCloud(points, normals, np.zeros(len(points), np.uint8))


@pytest.fixture(scope="module")
def full_mug() -> LabelledCloud:
    return read_ply(_PIPELINE.catalog.get("mug").require_cloud())


@pytest.fixture(scope="module")
def mug(full_mug: LabelledCloud) -> LabelledCloud:
    # every third point keeps the shape and thirds the clusterer's time
    m = full_mug
    return LabelledCloud(m.points_object[::3], m.normals_object[::3], m.labels[::3])


BAD_CLOUDS = {
    "empty": _cloud(np.zeros((0, 3))),
    "one point": _cloud(np.zeros((1, 3))),
    "coincident": _cloud(np.zeros((40, 3))),
}

# --- clusterers -------------------------------------------------------------------------------


@pytest.fixture(scope="module", params=CLUSTERERS)
def clusterer(
    request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory
) -> Clusterer:
    context = ClustererContext(cache_dir=Path(tmp_path_factory.mktemp("clusterer")))
    return _PIPELINE.registry.build_clusterer(request.param, context)


def test_a_segmentation_covers_every_point_once_in_the_object_frame(
    clusterer: Clusterer, mug: LabelledCloud
) -> None:
    result = clusterer.segment(mug, "container")
    assert isinstance(result, Segmentation)
    ids = result.segment_of_point
    assert ids.shape == (len(mug),) and np.issubdtype(ids.dtype, np.integer)
    assert sorted(s.id for s in result.segments) == list(range(len(result.segments)))
    counts = np.bincount(ids, minlength=len(result.segments))
    for s in result.segments:
        assert s.size == counts[s.id] > 0
        assert s.proposed in AREA_LABELS and s.label in AREA_LABELS
        members = mug.points_object[ids == s.id]
        assert np.allclose(s.centroid_object, members.mean(axis=0), atol=1e-6)
    assert set(np.unique(result.labels_per_point())) <= {0, 1, 2}
    assert result.time_s >= 0


def test_segmenting_is_deterministic(clusterer: Clusterer, mug: LabelledCloud) -> None:
    a, b = clusterer.segment(mug, "container"), clusterer.segment(mug, "container")
    assert np.array_equal(a.segment_of_point, b.segment_of_point)
    assert a.segments == b.segments


@pytest.mark.parametrize("bad", BAD_CLOUDS)
def test_a_degenerate_cloud_is_a_typed_error(clusterer: Clusterer, bad: str) -> None:
    with pytest.raises(NlmanipError):
        clusterer.segment(BAD_CLOUDS[bad], "tool")


def test_an_unknown_kind_is_a_typed_error(clusterer: Clusterer, mug: LabelledCloud) -> None:
    with pytest.raises(UnknownKind):
        clusterer.segment(mug, "banana")


# --- hands ------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", HANDS)
def test_a_hand_model_is_consistent_and_in_metres(name: str) -> None:
    hand: Hand = _PIPELINE.registry.build_hand(name)
    model = hand.model()
    assert isinstance(model, HandModel) and repr(model) == repr(hand.model())
    names = [f.name for f in model.fingers]
    assert names and len(set(names)) == len(names) and model.trigger_finger in names
    assert all(0 < s < 0.5 for s in model.palm_size_m)
    for finger in model.fingers:
        assert finger.joints and 0 < finger.tip_radius_m < 0.05
        joint_names = [j.name for j in finger.joints]
        for k, joint in enumerate(finger.joints):
            assert joint.kind in ("revolute", "prismatic")
            assert joint.lower <= joint.upper and math.isclose(np.linalg.norm(joint.axis), 1)
            assert all(abs(v) < 0.3 for v in joint.offset_m)
            assert joint.coupled_to is None or joint.coupled_to in joint_names[:k]


# --- grasp planners ---------------------------------------------------------------------------


@pytest.fixture(scope="module", params=PLANNERS)
def planner(request: pytest.FixtureRequest) -> GraspPlanner:
    return _PIPELINE.registry.build_grasp_planner(request.param)


def _request(cloud: LabelledCloud, task: str = "pick", kind: str = "container") -> GraspRequest:
    return GraspRequest("mug", cloud, kind, task, _PIPELINE.hand(), "dlr_hit_ii", seed=5)


def test_a_grasp_lies_on_the_cloud_in_the_object_frame(
    planner: GraspPlanner, full_mug: LabelledCloud
) -> None:
    grasp = planner.plan(_request(full_mug))
    assert isinstance(grasp, Grasp)
    assert (grasp.object, grasp.task, grasp.friction) == ("mug", "pick", 0.5)
    fingers = {f.name for f in _PIPELINE.hand().spec.fingers}
    tree = cKDTree(full_mug.points_object)
    assert grasp.contacts
    for contact in grasp.contacts:
        assert contact.finger in fingers and contact.label in AREA_LABELS
        distance, _ = tree.query(contact.position_object)
        assert distance < 0.01  # metres, object frame: on the surface
        assert math.isclose(float(np.linalg.norm(contact.normal_object)), 1.0, abs_tol=1e-3)
    assert math.isfinite(grasp.epsilon)


def test_grasping_is_deterministic_under_a_seed(
    planner: GraspPlanner, full_mug: LabelledCloud
) -> None:
    first, again = (planner.plan(_request(full_mug)) for _ in range(2))
    assert replace(first, time_s=0.0) == replace(again, time_s=0.0)


def test_bad_requests_are_typed_errors_before_any_planner_runs(full_mug: LabelledCloud) -> None:
    with pytest.raises(UnknownTask):
        _request(full_mug, task="dance")
    with pytest.raises(UnknownKind):
        _request(full_mug, kind="banana")
    with pytest.raises(DegenerateCloud):
        _request(BAD_CLOUDS["empty"])


@pytest.mark.parametrize("bad", ["one point", "coincident"])
def test_a_degenerate_cloud_gives_a_grasp_or_a_typed_error(planner: GraspPlanner, bad: str) -> None:
    try:
        grasp = planner.plan(_request(BAD_CLOUDS[bad]))
    except NlmanipError:
        return
    assert isinstance(grasp, Grasp)
