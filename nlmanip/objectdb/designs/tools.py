"""Tools: a handle to hold (F) and a working end that meets the world (E)."""

from __future__ import annotations

import numpy as np

from nlmanip.objectdb.designs import Design, Part
from nlmanip.objectdb.geometry.mesh import Mesh, box, cylinder, dish, rotation_about

# A 16-sided handle resting on a flat face; the blade lies in the handle's mid-plane, so it
# hovers a centimetre above the table (the handle carries the weight).
_KNIFE_R = 0.012
_KNIFE_AXIS = _KNIFE_R * np.cos(np.pi / 16)


def _tilted(mesh: Mesh, rise_rad: float, centre: tuple[float, float, float]) -> Mesh:
    """`mesh` pitched up towards +x by `rise_rad` and moved to `centre`."""
    return mesh.transformed(rotation_about(np.array([0.0, 1.0, 0.0]), -rise_rad), np.array(centre))


KNIFE = Design(
    name="knife",
    kind="tool",
    synonyms=("kitchen knife", "bread knife", "blade", "table knife"),
    verbs=("cut", "slice", "chop", "carve", "dice", "spread", "peel", "trim"),
    mass_kg=0.1,
    rgba=(0.75, 0.75, 0.8, 1.0),
    parts=(
        Part(
            "handle", "F", cylinder(_KNIFE_R, 0.11, "x", (-0.055, 0, _KNIFE_AXIS), 16, np.pi / 16)
        ),
        Part("blade", "E", box((0.142, 0.028, 0.004), (0.07, 0, _KNIFE_AXIS))),
    ),
)

# A hexagonal handle does not roll; with the phase below a flat face rests on the table.
_HEX_RADIUS = 0.015
_HEX_REST = _HEX_RADIUS * np.cos(np.pi / 6)
SCREWDRIVER = Design(
    name="screwdriver",
    kind="tool",
    synonyms=("driver", "flathead", "phillips screwdriver", "flat screwdriver"),
    verbs=("screw", "unscrew", "tighten", "loosen"),
    mass_kg=0.08,
    rgba=(0.85, 0.15, 0.15, 1.0),
    parts=(
        Part("handle", "F", cylinder(_HEX_RADIUS, 0.10, "x", (-0.05, 0, _HEX_REST), 6, np.pi / 6)),
        Part("shaft", "E", cylinder(0.003, 0.087, "x", (0.0425, 0, _HEX_REST), 10)),
        Part("tip", "E", box((0.012, 0.006, 0.0015), (0.09, 0, _HEX_REST))),
    ),
)

SPOON = Design(
    name="spoon",
    kind="tool",
    synonyms=("teaspoon", "tablespoon", "soup spoon"),
    verbs=("stir", "mix", "scoop", "serve", "eat", "taste"),
    mass_kg=0.04,
    rgba=(0.8, 0.8, 0.82, 1.0),
    parts=(
        # The handle rises from the table at its end to the rim of the bowl, as a spoon lies.
        Part("handle", "F", _tilted(box((0.13, 0.012, 0.004)), 0.0625, (-0.055, 0, 0.0065))),
        Part("bowl", "E", dish((0.03, 0.021, 0.011), 0.0015, (0.035, 0, 0.011))),
    ),
)

DESIGNS = (KNIFE, SCREWDRIVER, SPOON)
