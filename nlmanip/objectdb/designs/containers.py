"""Containers: hollow walls (convex pieces for the simulator) and a rim (E) kept free."""

from __future__ import annotations

from nlmanip.objectdb.designs import Design, Part
from nlmanip.objectdb.geometry.mesh import box, cylinder, frustum, tube

MUG = Design(
    name="mug",
    kind="container",
    synonyms=("cup", "coffee mug", "coffee cup", "tea mug"),
    verbs=("drink", "fill", "pour"),
    mass_kg=0.3,
    rgba=(0.9, 0.9, 0.85, 1.0),
    parts=(
        Part("bottom", "F", cylinder(0.04, 0.009, "z", (0, 0, 0.0045), 32)),
        Part("wall", "F", tube(0.04, 0.0355, 0.088, "z", (0, 0, 0.052), 32)),
        Part("rim", "E", tube(0.04, 0.0355, 0.011, "z", (0, 0, 0.1005), 32)),
        Part("handle_top", "F", box((0.016, 0.026, 0.008), (0, 0.051, 0.08))),
        Part("handle_bottom", "F", box((0.016, 0.026, 0.008), (0, 0.051, 0.03))),
        Part("handle_grip", "F", box((0.016, 0.008, 0.058), (0, 0.061, 0.055))),
    ),
)

GLASS = Design(
    name="glass",
    kind="container",
    synonyms=("drinking glass", "tumbler", "water glass"),
    verbs=("pour", "fill", "drink"),
    mass_kg=0.25,
    rgba=(0.7, 0.85, 0.95, 1.0),
    parts=(
        Part("bottom", "F", cylinder(0.032, 0.011, "z", (0, 0, 0.0055), 32)),
        Part("wall", "F", tube(0.033, 0.029, 0.091, "z", (0, 0, 0.0555), 32, taper=0.004)),
        Part("rim", "E", tube(0.037, 0.033, 0.013, "z", (0, 0, 0.1065), 32)),
    ),
)

BOTTLE = Design(
    name="bottle",
    kind="container",
    synonyms=("water bottle", "plastic bottle", "flask"),
    verbs=("pour", "fill", "drink"),
    mass_kg=0.45,
    rgba=(0.3, 0.7, 0.4, 1.0),
    parts=(
        Part("body", "F", cylinder(0.033, 0.171, "z", (0, 0, 0.0855), 40)),
        Part("shoulder", "F", frustum(0.033, 0.014, 0.041, "z", (0, 0, 0.19), 40)),
        Part("neck", "F", cylinder(0.014, 0.032, "z", (0, 0, 0.225), 24)),
        Part("mouth", "E", cylinder(0.016, 0.016, "z", (0, 0, 0.247), 24)),
    ),
)

BOWL = Design(
    name="bowl",
    kind="container",
    synonyms=("cereal bowl", "soup bowl", "salad bowl"),
    verbs=("serve", "mix", "eat"),
    mass_kg=0.3,
    rgba=(0.95, 0.95, 0.9, 1.0),
    parts=(
        Part("bottom", "F", cylinder(0.045, 0.009, "z", (0, 0, 0.0045), 40)),
        Part("wall", "F", tube(0.045, 0.04, 0.056, "z", (0, 0, 0.036), 40, taper=0.028)),
        Part("rim", "E", tube(0.074, 0.069, 0.011, "z", (0, 0, 0.0685), 40)),
    ),
)

DESIGNS = (MUG, GLASS, BOTTLE, BOWL)
