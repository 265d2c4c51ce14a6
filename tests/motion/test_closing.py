"""How the fingers close (`nlmanip_sim_pybullet.fingers`): from a pre-shape every touching
finger meets its contact at the same moment, as fingers closing from open do."""

from __future__ import annotations

import numpy as np
import pytest
from nlmanip_sim_pybullet.execute import PICK_OVERSHOOT
from nlmanip_sim_pybullet.fingers import closing_targets, meeting_points, ramp_at

from nlmanip.geometry import Pose
from nlmanip.pipeline import Pipeline
from nlmanip.stages.grasp import Contact, Grasp

_HAND = Pipeline().hand()
SPEC = _HAND.spec
OPEN = {f.name: tuple(float(v) for v in f.open_q()) for f in SPEC.fingers}


def _grasp(touching: tuple[str, ...]) -> Grasp:
    """A grasp whose touching fingers are closed a third of their range from open."""
    joints = {}
    for f in SPEC.fingers:
        lo, hi = f.limits()
        joints[f.name] = tuple(float(v) for v in np.clip(f.open_q() + 0.33 * (hi - lo), lo, hi))
    contacts = tuple(Contact(n, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), "F") for n in touching)
    return Grasp(
        object="knife",
        task="pick",
        hand="dlr_hit_ii",
        friction=0.5,
        hand_pose_object=Pose((0.0, 0.0, 0.0)),
        joints=joints,
        contacts=contacts,
        epsilon=0.01,
        regions=(),
    )


def test_from_the_open_hand_the_ramp_is_the_straight_one() -> None:
    grasp = _grasp(("thumb", "index", "middle"))
    assert meeting_points(grasp, OPEN, OPEN) == {}


def test_from_a_pre_shape_every_touching_finger_meets_its_contact_at_once() -> None:
    touching = ("thumb", "index", "middle")
    grasp = _grasp(touching)
    target = closing_targets(SPEC, grasp, PICK_OVERSHOOT)
    # each finger waits its own way out from its contact: the thumb near it, the others far
    shape = {
        n: tuple(np.asarray(grasp.joints[n]) + gap * (np.asarray(OPEN[n]) - grasp.joints[n]))
        for n, gap in zip(OPEN, (0.1, 0.6, 0.3, 0.0, 0.0), strict=True)
    }
    via = meeting_points(grasp, shape, OPEN)
    assert set(via) == set(touching)
    start = {n: np.asarray(q) for n, q in shape.items()}
    meet = 1 / (1 + PICK_OVERSHOOT)
    at_meet = ramp_at(start, target, meet, via, PICK_OVERSHOOT)
    for n in touching:
        assert np.allclose(at_meet[n], grasp.joints[n]), n
    # before that moment none has reached its contact; at the end all are at their targets
    early = ramp_at(start, target, 0.5 * meet, via, PICK_OVERSHOOT)
    for n in touching:
        assert not np.allclose(early[n], grasp.joints[n]), n
    end = ramp_at(start, target, 1.0, via, PICK_OVERSHOOT)
    for n in target:
        assert np.allclose(end[n], target[n]), n


@pytest.mark.parametrize("share", [0.0, 0.25, 0.5, 1.0])
def test_a_finger_without_a_contact_ramps_straight(share: float) -> None:
    grasp = _grasp(("thumb", "index", "middle"))
    target = closing_targets(SPEC, grasp, PICK_OVERSHOOT)
    start = {n: np.asarray(OPEN[n]) + 0.01 for n in OPEN}
    via = meeting_points(grasp, {n: tuple(q) for n, q in start.items()}, OPEN)
    got = ramp_at(start, target, share, via, PICK_OVERSHOOT)
    straight = (1 - share) * start["little"] + share * np.asarray(target["little"])
    assert np.allclose(got["little"], straight)
