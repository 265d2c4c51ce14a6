"""Supports: objects others are placed on (a tray's rim keeps them from sliding off)."""

from __future__ import annotations

from nlmanip.objectdb.designs import Design, Part
from nlmanip.objectdb.geometry.mesh import box, cylinder, tube

TRAY = Design(
    name="tray",
    kind="support",
    synonyms=("serving tray", "platter"),
    verbs=("carry", "serve"),
    mass_kg=0.5,
    rgba=(0.6, 0.45, 0.3, 1.0),
    parts=(
        Part("base", "F", box((0.36, 0.26, 0.01), (0, 0, 0.005))),
        Part("rim_front", "F", box((0.008, 0.26, 0.031), (0.176, 0, 0.0195))),
        Part("rim_back", "F", box((0.008, 0.26, 0.031), (-0.176, 0, 0.0195))),
        Part("rim_left", "F", box((0.36, 0.008, 0.031), (0, 0.126, 0.0195))),
        Part("rim_right", "F", box((0.36, 0.008, 0.031), (0, -0.126, 0.0195))),
    ),
)

PLATE = Design(
    name="plate",
    kind="support",
    synonyms=("dish", "dinner plate"),
    verbs=("serve", "eat"),
    mass_kg=0.45,
    rgba=(0.95, 0.95, 0.95, 1.0),
    parts=(
        Part("base", "F", cylinder(0.1, 0.008, "z", (0, 0, 0.004), 48)),
        Part("rim", "F", tube(0.112, 0.099, 0.018, "z", (0, 0, 0.009), 48, taper=0.006)),
    ),
)

DESIGNS = (TRAY, PLATE)
