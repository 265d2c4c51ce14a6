"""Grip forces that cancel out on the object (`nlmanip_sim_pybullet.grip`)."""

from __future__ import annotations

import numpy as np
from nlmanip_sim_pybullet.grip import MIN_SHARE, grip_shares, resists_pivot

from nlmanip.geometry import Pose
from nlmanip.stages.grasp import Contact, Grasp

FINGERS = ("thumb", "index", "middle", "ring", "little")


def _grasp(
    contacts: list[tuple[str, tuple[float, float, float], tuple[float, float, float]]],
) -> Grasp:
    return Grasp(
        object="bottle",
        task="pick",
        hand="dlr_hit_ii",
        friction=0.5,
        contacts=tuple(Contact(f, p, n, "F") for f, p, n in contacts),
        epsilon=0.05,
        regions=(),
        hand_pose_object=Pose((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)),
        joints={},
        time_s=0.0,
    )


def _net(grasp: Grasp, shares: dict[str, float]) -> tuple[float, float]:
    """|net force| and |net torque| [share·m] of each contact pushing inward with its share."""
    p = np.array([c.position_object for c in grasp.contacts])
    f = (
        -np.array([c.normal_object for c in grasp.contacts])
        * np.array([shares[c.finger] for c in grasp.contacts])[:, None]
    )
    torque = np.cross(p - p.mean(axis=0), f).sum(axis=0)
    return float(np.linalg.norm(f.sum(axis=0))), float(np.linalg.norm(torque))


def test_four_fingers_against_a_thumb_squeeze_softer_so_the_forces_cancel() -> None:
    # the bottle's side grasp: four fingers stacked on one side, the thumb low on the other
    grasp = _grasp(
        [
            ("thumb", (0.033, 0.0, 0.074), (1.0, 0.0, 0.0)),
            ("index", (-0.033, 0.0, 0.154), (-1.0, 0.0, 0.0)),
            ("middle", (-0.033, 0.0, 0.125), (-1.0, 0.0, 0.0)),
            ("ring", (-0.033, 0.0, 0.100), (-1.0, 0.0, 0.0)),
            ("little", (-0.033, 0.0, 0.038), (-1.0, 0.0, 0.0)),
        ]
    )
    shares = grip_shares(grasp, FINGERS)
    assert abs(shares["thumb"] - 1.0) < 1e-9
    assert all(MIN_SHARE <= shares[f] < 1.0 for f in FINGERS[1:])
    full = dict.fromkeys(FINGERS, 1.0)
    force, torque = _net(grasp, shares)
    force_full, torque_full = _net(grasp, full)
    assert force_full == 3.0  # all at full effort: three fingers' worth pushes the bottle
    assert force < 0.5 * force_full and torque < torque_full


def test_an_opposed_pinch_squeezes_both_fingers_fully() -> None:
    grasp = _grasp(
        [
            ("thumb", (0.03, 0.0, 0.05), (1.0, 0.0, 0.0)),
            ("index", (-0.03, 0.0, 0.05), (-1.0, 0.0, 0.0)),
        ]
    )
    shares = grip_shares(grasp, FINGERS)
    assert shares["thumb"] == 1.0 and abs(shares["index"] - 1.0) < 1e-9
    assert max(_net(grasp, shares)) < 1e-9


def test_fingers_left_out_or_without_a_contact_keep_full_effort() -> None:
    grasp = _grasp(
        [
            ("thumb", (0.03, 0.0, 0.05), (1.0, 0.0, 0.0)),
            ("index", (-0.03, 0.0, 0.08), (-1.0, 0.0, 0.0)),
            ("middle", (-0.03, 0.0, 0.02), (-1.0, 0.0, 0.0)),
        ]
    )
    shares = grip_shares(grasp, ("thumb", "middle", "ring"))  # index left out (a trigger)
    assert shares["ring"] == 1.0 and "index" not in shares


def test_an_object_too_heavy_for_the_balanced_grip_gets_every_finger_at_full_effort() -> None:
    grasp = _grasp(
        [
            ("thumb", (0.033, 0.0, 0.074), (1.0, 0.0, 0.0)),
            ("index", (-0.033, 0.0, 0.154), (-1.0, 0.0, 0.0)),
            ("middle", (-0.033, 0.0, 0.125), (-1.0, 0.0, 0.0)),
            ("ring", (-0.033, 0.0, 0.100), (-1.0, 0.0, 0.0)),
        ]
    )
    com = np.array([0.0, 0.0, 0.09])
    light = grip_shares(grasp, FINGERS, np.array([0.0, 0.0, -4.4]), com)  # the 0.45 kg bottle
    assert min(light.values()) < 1.0
    heavy = grip_shares(grasp, FINGERS, np.array([0.0, 0.0, -40.0]), com)  # a 4 kg one
    assert heavy == dict.fromkeys(FINGERS, 1.0)


MUG_WEIGHT_N = 2.94


def test_a_level_grasp_with_slack_upper_fingers_does_not_resist_a_pivot_when_lifted() -> None:
    # the mug held level: thumb and little finger low on opposite sides, the other fingers
    # above; balanced, only their slack friction brakes a turn about the thumb-little line
    level = _grasp(
        [
            ("thumb", (0.0395, -0.005, 0.035), (0.995, -0.098, 0.0)),
            ("index", (-0.0397, 0.003, 0.071), (-0.995, 0.098, 0.0)),
            ("middle", (-0.039, 0.008, 0.046), (-0.957, 0.290, 0.0)),
            ("ring", (-0.0397, 0.003, 0.024), (-0.995, 0.098, 0.0)),
            ("little", (-0.0397, 0.003, 0.030), (-0.995, 0.098, 0.0)),
        ]
    )
    balanced = {"thumb": 1.0, "index": 0.3, "middle": 0.3, "ring": 0.3, "little": 0.86}
    assert not resists_pivot(level, balanced, MUG_WEIGHT_N)
    assert resists_pivot(level, dict.fromkeys(FINGERS, 1.0), MUG_WEIGHT_N)


def test_the_bottles_balanced_side_grasp_resists_a_pivot() -> None:
    # the bottle's: the middle finger presses half-hard 5 cm above the thumb-little line
    bottle = _grasp(
        [
            ("thumb", (0.033, -0.001, 0.074), (0.997, -0.079, 0.0)),
            ("index", (-0.032, 0.010, 0.154), (-0.972, 0.233, 0.0)),
            ("middle", (-0.032, 0.009, 0.125), (-0.972, 0.233, 0.0)),
            ("ring", (-0.031, 0.011, 0.100), (-0.924, 0.383, 0.0)),
            ("little", (-0.030, 0.013, 0.038), (-0.924, 0.383, 0.0)),
        ]
    )
    balanced = {"thumb": 1.0, "index": 0.3, "middle": 0.48, "ring": 0.3, "little": 0.54}
    assert resists_pivot(bottle, balanced, 0.45 * 9.81)
