"""Devices: a trigger (A) must be pressed by one finger while the others hold the body.

Adjacent parts overlap by a millimetre or more, so no face of one lies on a face of another.
"""

from __future__ import annotations

from nlmanip.objectdb.designs import Design, Part
from nlmanip.objectdb.geometry.mesh import box, cylinder, frustum

SPRAY_BOTTLE = Design(
    name="spray_bottle",
    kind="device",
    synonyms=("spray bottle", "spray", "sprayer", "atomizer", "spritzer"),
    verbs=("spray", "clean", "wipe", "mist", "water", "use"),
    mass_kg=0.35,
    rgba=(0.2, 0.55, 0.85, 1.0),
    parts=(
        Part("body", "F", cylinder(0.033, 0.16, "z", (0, 0, 0.08), 40)),
        Part("shoulder", "F", frustum(0.033, 0.016, 0.02, "z", (0, 0, 0.169), 40)),
        Part("neck", "F", cylinder(0.016, 0.03, "z", (0, 0, 0.193), 24)),
        Part("head", "F", box((0.075, 0.032, 0.035), (0.015, 0, 0.225))),
        Part("nozzle", "E", cylinder(0.008, 0.018, "x", (0.0605, 0, 0.232), 16)),
        Part("trigger", "A", box((0.012, 0.02, 0.05), (0.038, 0, 0.185))),
    ),
)

DRILL = Design(
    name="drill",
    kind="device",
    synonyms=("power drill", "electric drill", "driller", "drill driver", "cordless drill"),
    verbs=("drill", "bore", "screw", "use"),
    mass_kg=0.8,
    rgba=(0.9, 0.45, 0.1, 1.0),
    parts=(
        Part("housing", "F", cylinder(0.032, 0.15, "x", (0.0, 0, 0.19), 32)),
        Part("chuck", "E", frustum(0.02, 0.014, 0.04, "x", (0.093, 0, 0.19), 24)),
        Part("bit", "E", cylinder(0.004, 0.05, "x", (0.135, 0, 0.19), 12)),
        Part("grip", "F", box((0.04, 0.034, 0.135), (-0.02, 0, 0.1025))),
        Part("trigger", "A", box((0.015, 0.018, 0.028), (0.0055, 0, 0.14))),
        Part("battery", "F", box((0.09, 0.07, 0.04), (-0.015, 0, 0.02))),
    ),
)

DESIGNS = (SPRAY_BOTTLE, DRILL)
