"""G1 = (R ∩ F) − (A ∪ E) for pick and place, G2 = (R ∩ (F ∪ A)) − E for use (paper §4.2)."""

from __future__ import annotations

import numpy as np

from nlmanip.objectdb.ply import LABEL_A, LABEL_E, LABEL_F
from nlmanip.stages.regions import allowed_mask, forbidden, graspable

LABELS = np.array([LABEL_F, LABEL_F, LABEL_A, LABEL_A, LABEL_E, LABEL_E], np.uint8)
REACH = {"thumb": np.array([0, 2, 4]), "index": np.array([1, 3, 5]), "middle": np.array([0, 1])}


def test_g1_touches_only_free_area() -> None:
    g = graspable(REACH, LABELS, "pick", "device", "index")
    assert {k: v.tolist() for k, v in g.items()} == {"thumb": [0], "index": [1], "middle": [0, 1]}


def test_g2_keeps_the_environment_area_free_for_a_tool() -> None:
    g = graspable(REACH, LABELS, "use", "tool", "index")
    assert {k: v.tolist() for k, v in g.items()} == {
        "thumb": [0, 2],
        "index": [1, 3],
        "middle": [0, 1],
    }


def test_a_device_use_puts_the_trigger_finger_on_a_and_the_others_on_f() -> None:
    g = graspable(REACH, LABELS, "use", "device", "index")
    assert {k: v.tolist() for k, v in g.items()} == {"thumb": [0], "index": [3], "middle": [0, 1]}


def test_sets_never_leave_r() -> None:
    for task, kind in [("pick", "tool"), ("use", "tool"), ("use", "device"), ("pick", "passive")]:
        for finger, idx in graspable(REACH, LABELS, task, kind, "index").items():
            assert set(idx) <= set(REACH[finger])


def test_allowed_mask_is_per_finger() -> None:
    mask = allowed_mask(LABELS, "use", "device", ("thumb", "index"), "index")
    assert mask[:, 0].tolist() == [True, True, False, False, False, False]
    assert mask[:, 1].tolist() == [False, False, True, True, False, False]


def test_forbidden_areas_follow_the_contract() -> None:
    assert forbidden(LABELS, "use").tolist() == [False] * 4 + [True] * 2
    assert forbidden(LABELS, "pick").tolist() == [False] * 2 + [True] * 4


def test_a_box_trigger_is_pressed_on_its_front_not_its_bottom() -> None:
    """A box-shaped trigger's face normals cancel out; the front is where it sticks out of
    the body — +x for both shipped devices (the way their nozzle and chuck point)."""
    from pathlib import Path

    from nlmanip.objectdb.ply import read_ply
    from nlmanip.stages.regions import press_face

    root = Path(__file__).resolve().parents[2] / "objectdb"
    for name in ("spray_bottle", "drill"):
        cloud = read_ply(root / name / "cloud.ply")
        front = press_face(cloud.labels, cloud.normals_object, cloud.points_object)
        a = cloud.labels == LABEL_A
        assert 0 < front.sum() < a.sum() / 2, name
        mean = cloud.normals_object[front].mean(axis=0)
        assert mean[0] > 0.9, (name, mean)
