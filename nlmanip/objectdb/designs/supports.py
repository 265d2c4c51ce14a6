"""Supports: objects others are placed on (a tray's rim keeps them from sliding off), or under
(a shelf's board stands on two side panels, with room beneath it for a mug or a glass)."""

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
        # the rim stands on the base, 2 mm clear of the table as a real plate's does: resting
        # on the table, each of its 48 pieces was 4 contacts for the solver at every step
        Part("rim", "F", tube(0.112, 0.099, 0.016, "z", (0, 0, 0.011), 48, taper=0.006)),
    ),
)

#: The board's underside is this high above the table [m]: a mug (10.6 cm) or a glass (12 cm)
#: goes under it held from the side, with room above for the hand's back.
SHELF_CLEARANCE_M = 0.22

SHELF = Design(
    name="shelf",
    kind="support",
    synonyms=("rack", "bookshelf", "shelving"),
    verbs=("store", "stack"),
    # heavy enough that a carried mug grazing a panel does not shift it
    mass_kg=2.0,
    rgba=(0.75, 0.6, 0.4, 1.0),
    parts=(
        Part("board", "F", box((0.16, 0.40, 0.02), (0, 0, SHELF_CLEARANCE_M + 0.01))),
        Part("panel_left", "F", box((0.16, 0.015, SHELF_CLEARANCE_M), (0, 0.1925, 0.11))),
        Part("panel_right", "F", box((0.16, 0.015, SHELF_CLEARANCE_M), (0, -0.1925, 0.11))),
    ),
)

DESIGNS = (TRAY, PLATE, SHELF)
