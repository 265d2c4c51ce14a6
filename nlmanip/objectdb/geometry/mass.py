"""Mass properties of a solid given as convex pieces of uniform density."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from nlmanip.objectdb.geometry.mesh import Array, Mesh


@dataclass(frozen=True)
class MassProperties:
    """`mass_kg`; `com_object` (3,) [m]; `inertia_com` (3, 3) [kg·m²] about the centre of mass,
    axes of the object frame."""

    mass_kg: float
    com_object: Array
    inertia_com: Array


def _piece_moments(piece: Mesh) -> tuple[float, Array, Array]:
    """Volume, first moment and second-moment matrix ∫ x xᵀ dV of a closed mesh (tetrahedra)."""
    a, b, c = (piece.vertices[piece.faces[:, i]] for i in range(3))
    det = np.einsum("ij,ij->i", a, np.cross(b, c))  # 6 × signed tetra volume with the origin
    volume = det.sum() / 6.0
    first = (det[:, None] * (a + b + c)).sum(axis=0) / 24.0
    s = a + b + c
    outer = np.einsum("i,ij,ik->jk", det, s, s) + sum(
        np.einsum("i,ij,ik->jk", det, v, v) for v in (a, b, c)
    )
    second = outer / 120.0
    return float(volume), first, second


def mass_properties(pieces: list[Mesh], mass_kg: float) -> MassProperties:
    volume, first, second = 0.0, np.zeros(3), np.zeros((3, 3))
    for piece in pieces:
        v, f, s = _piece_moments(piece)
        volume, first, second = volume + v, first + f, second + s
    density = mass_kg / volume
    com = first / volume
    second_com = density * (second - volume * np.outer(com, com))
    inertia = np.trace(second_com) * np.eye(3) - second_com
    return MassProperties(mass_kg, com, inertia)
