"""The built-in hands: a DLR/HIT II-like five-finger hand, a three-finger hand, a parallel jaw.

Hand frame (see `nlmanip.stages.hand`): palm surface at z = 0, +z towards the object. Fingers
stand on the palm's +x edge and curl towards −x; the thumb stands on the −x edge and curls
towards +x, so an object in front of the palm is wrapped between them.

DLR/HIT hand II: five identical fingers, each with three actuated joints (abduction, proximal
and middle flexion) and a distal joint coupled 1:1 to the middle one. Its link lengths here are
55, 35 and 30 mm with a 10 mm fingertip, about the real hand's (it is 1.5 times a human hand).
"""

from __future__ import annotations

from nlmanip.stages.hand import Finger, Hand, HandModel, Joint

_CURL_IN = (0.0, -1.0, 0.0)  # a +x-edge finger curls towards −x
_CURL_OUT = (0.0, 1.0, 0.0)  # the thumb curls towards +x
_OPEN = -0.35  # proximal joints may open 20° outwards to take wide objects


def _finger(
    name: str, x: float, y: float, curl: tuple[float, float, float], abduct: float
) -> Finger:
    joints = (
        Joint(f"{name}_abduction", "revolute", (1.0, 0.0, 0.0), (0, 0, 0.0), -abduct, abduct,
              max_effort=0.5),
        Joint(f"{name}_proximal", "revolute", curl, (0, 0, 0.055), _OPEN, 1.57, max_effort=0.5),
        Joint(f"{name}_middle", "revolute", curl, (0, 0, 0.035), 0.0, 1.57, max_effort=0.4),
        Joint(f"{name}_distal", "revolute", curl, (0, 0, 0.030), 0.0, 1.57, f"{name}_middle", 1.0,
              max_effort=0.3),
    )  # fmt: skip
    closing = (-1.0, 0.0, 0.0) if curl == _CURL_IN else (1.0, 0.0, 0.0)
    return Finger(name, (x, y, 0.0), (0.0, 0.0, 0.0), joints, 0.01, closing)


class DlrHitHand(Hand):
    """DLR/HIT hand II-like: five 3-DOF fingers with coupled distal joints (the paper's hand)."""

    def model(self) -> HandModel:
        fingers = (
            _finger("thumb", -0.045, 0.0, _CURL_OUT, 0.26),
            _finger("index", 0.04, 0.036, _CURL_IN, 0.26),
            _finger("middle", 0.04, 0.012, _CURL_IN, 0.26),
            _finger("ring", 0.04, -0.012, _CURL_IN, 0.26),
            _finger("little", 0.04, -0.036, _CURL_IN, 0.26),
        )
        return HandModel(
            name="dlr_hit_ii",
            fingers=fingers,
            palm_size_m=(0.10, 0.11, 0.03),
            trigger_finger="index",
            notes="five fingers, 3 actuated joints each + coupled distal joint",
        )


def _two_link(name: str, x: float, y: float, curl: tuple[float, float, float]) -> Finger:
    # a base that swivels (as the Schunk SDH's do) lets the fingers reach off their plane
    joints = (
        Joint(
            f"{name}_swivel", "revolute", (1.0, 0.0, 0.0), (0, 0, 0.0), -0.35, 0.35, max_effort=0.6
        ),
        Joint(f"{name}_proximal", "revolute", curl, (0, 0, 0.06), _OPEN, 1.57, max_effort=0.6),
        Joint(f"{name}_distal", "revolute", curl, (0, 0, 0.05), 0.0, 1.57, max_effort=0.4),
    )
    closing = (-1.0, 0.0, 0.0) if curl == _CURL_IN else (1.0, 0.0, 0.0)
    return Finger(name, (x, y, 0.0), (0.0, 0.0, 0.0), joints, 0.011, closing)


class ThreeFingerHand(Hand):
    """A three-finger hand (two fingers against a thumb): a swivelling base and two flexion
    joints each, after the Schunk SDH."""

    def model(self) -> HandModel:
        return HandModel(
            name="three_finger",
            fingers=(
                _two_link("thumb", -0.045, 0.0, _CURL_OUT),
                _two_link("finger_a", 0.04, 0.028, _CURL_IN),
                _two_link("finger_b", 0.04, -0.028, _CURL_IN),
            ),
            palm_size_m=(0.10, 0.09, 0.03),
            trigger_finger="finger_a",
        )


class ParallelJawGripper(Hand):
    """A parallel-jaw gripper: two jaws on prismatic joints with flat pads."""

    def model(self) -> HandModel:
        def jaw(name: str, sign: float) -> Finger:
            joint = Joint(
                f"{name}_slide", "prismatic", (sign, 0.0, 0.0), (0, 0, 0), 0.004, 0.05,
                link_radius_m=0.008, max_effort=40.0,
            )  # fmt: skip
            # the jaw's body reaches 7 cm out of the palm; its pad faces the other jaw
            closing = (-sign, 0.0, 0.0)
            return Finger(
                name, (0.0, 0.0, 0.07), (0.0, 0.0, 0.0), (joint,), 0.005, closing, (0.011, 0.016)
            )

        return HandModel(
            name="parallel_jaw",
            fingers=(jaw("jaw_a", 1.0), jaw("jaw_b", -1.0)),
            palm_size_m=(0.12, 0.05, 0.03),
            trigger_finger="jaw_a",
            pad_radius_m=0.008,
            notes="two jaws with 22 x 32 mm pads, stroke 46 mm each, opening 8 to 100 mm",
        )
