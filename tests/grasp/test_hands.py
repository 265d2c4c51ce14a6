"""The hands: URDFs from their models, forward kinematics against pybullet, IK round trips."""

from __future__ import annotations

import numpy as np
import pybullet
import pytest

from nlmanip.pipeline import Pipeline
from nlmanip.stages.hand import Hand
from nlmanip.stages.hand_urdf import hand_urdf
from nlmanip.stages.regions import reach_grid, reachable

HANDS = ("dlr_hit_ii", "three_finger", "parallel_jaw")


@pytest.fixture(scope="module", params=HANDS)
def hand(request: pytest.FixtureRequest, pipeline: Pipeline) -> Hand:
    return pipeline.hand(request.param)


def test_the_builtin_hands_are_registered(pipeline: Pipeline) -> None:
    assert set(HANDS) <= set(pipeline.registry.names("hand"))


def test_committed_urdf_is_what_the_model_generates(pipeline: Pipeline, hand: Hand) -> None:
    path = pipeline.settings.paths.objectdb / "robots" / f"{hand.spec.name}.urdf"
    assert path.read_text() == hand_urdf(hand.spec), "run scripts/build_robots.py"


def test_dlr_hand_is_five_fingers_of_three_actuated_joints_and_a_coupled_one(
    pipeline: Pipeline,
) -> None:
    spec = pipeline.hand("dlr_hit_ii").spec
    assert len(spec.fingers) == 5 and spec.trigger_finger == "index"
    for f in spec.fingers:
        assert len(f.actuated) == 3 and len(f.joints) == 4
        distal = f.joints[-1]
        assert distal.coupled_to == f.joints[-2].name and distal.ratio == 1.0
        q = f.full_q(np.array([[0.1, 0.4, 0.7]]))[0]
        assert q[-1] == q[-2]


def test_forward_kinematics_matches_pybullet_on_the_urdf(pipeline: Pipeline, hand: Hand) -> None:
    client = pybullet.connect(pybullet.DIRECT)
    try:
        path = pipeline.settings.paths.objectdb / "robots" / f"{hand.spec.name}.urdf"
        body = pybullet.loadURDF(str(path), useFixedBase=True, physicsClientId=client)
        index = {
            pybullet.getJointInfo(body, i, physicsClientId=client)[1].decode(): i
            for i in range(pybullet.getNumJoints(body, physicsClientId=client))
        }
        rng = np.random.default_rng(0)
        for f in hand.spec.fingers:
            lo, hi = f.limits()
            for _ in range(4):
                qa = rng.uniform(lo, hi)
                for joint, value in zip(f.joints, f.full_q(qa)[0], strict=True):
                    pybullet.resetJointState(body, index[joint.name], value, physicsClientId=client)
                last = f.joints[-1]
                state = pybullet.getLinkState(
                    body, index[last.name], computeForwardKinematics=True, physicsClientId=client
                )
                frame = np.array(pybullet.getMatrixFromQuaternion(state[5])).reshape(3, 3)
                tip = np.array(state[4]) + frame @ np.array(last.offset_m)
                assert np.linalg.norm(tip - f.tip_centres(qa)[0]) < 1e-6
    finally:
        pybullet.disconnect(client)


def test_inverse_kinematics_round_trips(hand: Hand) -> None:
    rng = np.random.default_rng(1)
    for f in hand.spec.fingers:
        lo, hi = f.limits()
        q = rng.uniform(lo, hi, size=(20, len(lo)))
        targets = f.tip_centres(q)
        solved, ok = hand.inverse_many(f.name, targets)
        assert ok.mean() >= 0.9
        assert np.all(np.linalg.norm(f.tip_centres(solved[ok]) - targets[ok], axis=1) < 1.5e-3)
        assert np.all((solved >= lo - 1e-12) & (solved <= hi + 1e-12))


def test_inverse_kinematics_refuses_what_is_out_of_reach(hand: Hand) -> None:
    f = hand.spec.fingers[0]
    assert hand.inverse(f.name, np.array([0.0, 0.0, 1.0])) is None


def test_a_pad_takes_contacts_anywhere_on_its_face(pipeline: Pipeline) -> None:
    hand = pipeline.hand("parallel_jaw")
    jaw = hand.spec.fingers[0]
    assert jaw.has_pad
    centre = jaw.tip_centres(np.array([[0.02]]))[0]
    a, b = jaw.pad_half_m
    on_pad = centre + 0.8 * a * jaw.pad_axes[0] - 0.8 * b * jaw.pad_axes[1]
    off_pad = centre + 1.5 * a * jaw.pad_axes[0]
    _, ok = hand.inverse_many(jaw.name, np.stack([on_pad, off_pad]))
    assert ok.tolist() == [True, False]


def test_the_reach_grid_holds_every_workspace_sample(hand: Hand) -> None:
    grid = reach_grid(hand)
    for k, f in enumerate(hand.spec.fingers):
        tips = hand.workspace(f.name).tip_centres
        tips = tips[tips[:, 2] > f.tip_radius_m + 0.002]
        assert grid.contains(k, tips).all()
        assert not grid.contains(k, tips + np.array([0.0, 0.0, 0.5])).any()


def test_reachable_points_face_the_closing_finger(pipeline: Pipeline) -> None:
    hand = pipeline.hand("dlr_hit_ii")
    thumb = hand.spec.fingers[0]
    tip = thumb.tip_centres(np.array([[0.0, 0.8, 0.8]]))[0]
    closing = np.asarray(thumb.closing_hand)
    # a surface point just ahead of the tip, facing it, is reachable; facing away it is not
    point = tip + thumb.tip_radius_m * closing
    normals = np.stack([-closing, closing])
    reach = reachable(hand, np.stack([point, point]), normals)
    assert reach[thumb.name].tolist() == [0]


def test_letting_go_opens_every_finger_but_keeps_its_spread(hand: Hand) -> None:
    # a spread swung back to centre as the hand lets go sweeps across the object set down
    spec = hand.spec
    rng = np.random.default_rng(0)
    held = {}
    for f in spec.fingers:
        lo, hi = f.limits()
        held[f.name] = tuple(float(v) for v in rng.uniform(lo, hi))
    opened = spec.let_go(held)
    spreads = 0
    for f in spec.fingers:
        q, open_q = np.asarray(opened[f.name]), f.open_q()
        closing = np.asarray(f.closing_hand)
        # every tip drawn back along its closing direction as far as the open hand's...
        assert f.tip_centres(q)[0] @ closing == pytest.approx(
            f.tip_centres(open_q)[0] @ closing, abs=1e-6
        )
        # ...and a joint left off its open value is a held one that moves the tip sideways
        for k in np.flatnonzero(~np.isclose(q, open_q)):
            assert q[k] == pytest.approx(held[f.name][k])
            trial = open_q.copy()
            trial[k] = f.limits()[1][k]
            assert f.tip_centres(trial)[0] @ closing == pytest.approx(
                f.tip_centres(open_q)[0] @ closing, abs=1e-6
            )
            spreads += 1
    if spec.name == "dlr_hit_ii":
        assert spreads == 5  # one abduction joint per finger


def test_a_finger_reaching_out_straight_presses_less_than_one_curled_round(
    pipeline: Pipeline,
) -> None:
    finger = pipeline.hand("dlr_hit_ii").spec.finger("index")
    lo, hi = finger.limits()
    closing = np.asarray(finger.closing_hand, float)
    straight = np.clip(np.zeros(len(lo)), lo, hi)
    curled = straight.copy()
    curled[1:] = 0.5 * hi[1:]  # the flexion joints half-way to their limits
    out = finger.press_capacity_n(straight, closing)
    round_ = finger.press_capacity_n(curled, closing)
    assert 0 < out < round_ < float("inf")
    # no more than the proximal motor's effort over the whole finger's length as a lever
    _, positions = finger._walk(straight[None])
    lever = float(np.linalg.norm(positions[-1][0] - positions[1][0]))
    assert out <= finger.joints[1].max_effort / lever + 1e-9
