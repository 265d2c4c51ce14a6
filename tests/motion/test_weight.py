"""How many times over a grasp carries its object's weight (`nlmanip_motion_ompl.weight`)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from nlmanip_motion_ompl.weight import FINGER_FORCE_N, carry_margin

from nlmanip.geometry import Pose
from nlmanip.stages.grasp import Contact, Grasp
from nlmanip.stages.simulate import Inertial

DOWN = np.array([0.0, 0.0, -9.81])


def _grasp(contacts: list[tuple[tuple[float, float, float], tuple[float, float, float]]]) -> Grasp:
    fingers = ("thumb", "index", "middle", "ring", "little")
    return Grasp(
        object="box",
        task="pick",
        hand="dlr_hit_ii",
        friction=0.5,
        contacts=tuple(Contact(f, p, n, "F") for f, (p, n) in zip(fingers, contacts, strict=False)),
        epsilon=0.05,
        regions=(),
        hand_pose_object=Pose((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)),
        joints={},
        time_s=0.0,
    )


# a pinch of a box's sides, level with its centre of mass, by three fingers against a thumb
PINCH = [
    ((0.04, 0.0, 0.05), (1.0, 0.0, 0.0)),
    ((-0.04, 0.02, 0.05), (-1.0, 0.0, 0.0)),
    ((-0.04, 0.0, 0.05), (-1.0, 0.0, 0.0)),
    ((-0.04, -0.02, 0.05), (-1.0, 0.0, 0.0)),
]


def test_friction_at_the_fingertips_bounds_the_weight_carried() -> None:
    light = Inertial(0.1, (0.0, 0.0, 0.05), 1.0)
    heavy = Inertial(1.0, (0.0, 0.0, 0.05), 1.0)
    margin_light = carry_margin(_grasp(PINCH), light, DOWN)
    margin_heavy = carry_margin(_grasp(PINCH), heavy, DOWN)
    # the thumb's cone bounds it: it carries μ · FINGER_FORCE_N upward, and so do the three
    # opposite fingers together (their normal forces must balance the thumb's)
    assert margin_heavy == pytest.approx(2 * FINGER_FORCE_N / 9.81, rel=0.05)
    assert margin_light == pytest.approx(min(10.0, 10 * margin_heavy), rel=0.05)
    slippery = Inertial(1.0, (0.0, 0.0, 0.05), 0.25)
    assert carry_margin(_grasp(PINCH), slippery, DOWN) < 0.3 * margin_heavy


def test_a_centre_of_mass_far_out_of_the_contacts_is_carried_fewer_times() -> None:
    near = Inertial(0.8, (0.0, 0.0, 0.05), 1.0)
    far = Inertial(0.8, (0.0, 0.15, 0.05), 1.0)  # 15 cm out along the grasp's line
    assert carry_margin(_grasp(PINCH), far, DOWN) < 0.5 * carry_margin(_grasp(PINCH), near, DOWN)


def test_no_contacts_carry_nothing() -> None:
    assert carry_margin(_grasp([]), Inertial(0.1, (0.0, 0.0, 0.0), 1.0), DOWN) == 0.0


def test_fingers_reaching_out_straight_carry_what_their_motors_press(pipeline) -> None:  # type: ignore[no-untyped-def]
    hand = pipeline.hand("dlr_hit_ii")
    straight = {f.name: tuple(np.clip(0.0, *f.limits())) for f in hand.spec.fingers}
    grasp = replace(_grasp(PINCH), joints=straight)
    heavy = Inertial(1.0, (0.0, 0.0, 0.05), 1.0)
    assumed = carry_margin(grasp, heavy, DOWN)
    pressed = carry_margin(grasp, heavy, DOWN, hand=hand)
    # the thumb's cone bounds it, now with what the straight thumb presses along -x
    thumb = hand.spec.finger("thumb")
    presses = thumb.press_capacity_n(np.asarray(straight["thumb"]), np.array([-1.0, 0.0, 0.0]))
    assert presses < FINGER_FORCE_N
    assert pressed == pytest.approx(assumed * presses / FINGER_FORCE_N, rel=0.05)
