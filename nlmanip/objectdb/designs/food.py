"""Passive objects acted upon (cut, served): no area is reserved on them."""

from __future__ import annotations

from nlmanip.objectdb.designs import Design, Part
from nlmanip.objectdb.geometry.mesh import box, half_cylinder

BREAD = Design(
    name="bread",
    kind="passive",
    synonyms=("loaf", "loaf of bread", "baguette"),
    verbs=("eat", "cut", "slice"),
    mass_kg=0.35,
    rgba=(0.8, 0.6, 0.3, 1.0),
    parts=(
        Part("loaf", "F", box((0.24, 0.1, 0.052), (0, 0, 0.026))),
        Part("crust", "F", half_cylinder(0.05, 0.24, (0, 0, 0.05), 16)),
    ),
)

DESIGNS = (BREAD,)
