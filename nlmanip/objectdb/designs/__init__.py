"""The built-in objects, designed from parts (`scripts/build_objects.py` builds them).

Object frame convention: origin at the centre of the footprint on the resting plane (z = 0 is
where the object stands), +z up, +x towards the functional end (nozzle, chuck, blade tip), so a
scene pose places the object as it rests. Sizes are metres, masses kilograms.

Each part carries a `truth` label (A, E or F) that is *construction ground truth*: it is used to
measure the clustering, never written as the object's labels — those come from LCCP and a
person's review.
"""

from __future__ import annotations

from dataclasses import dataclass

from nlmanip.objectdb.geometry.mesh import Mesh


@dataclass(frozen=True)
class Part:
    """A named watertight solid of an object, with its ground-truth area label."""

    name: str
    truth: str
    mesh: Mesh


@dataclass(frozen=True)
class Design:
    """Everything `object.yaml`, the mesh, the URDF and the cloud are generated from."""

    name: str
    kind: str
    synonyms: tuple[str, ...]
    verbs: tuple[str, ...]
    mass_kg: float
    parts: tuple[Part, ...]
    rgba: tuple[float, float, float, float] = (0.7, 0.7, 0.7, 1.0)
    friction: float = 1.0


def all_designs() -> dict[str, Design]:
    from nlmanip.objectdb.designs import containers, devices, food, supports, tools

    designs: dict[str, Design] = {}
    for module in (devices, tools, containers, supports, food):
        for design in module.DESIGNS:
            designs[design.name] = design
    return designs
