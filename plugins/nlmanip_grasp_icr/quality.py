"""Grasp quality: the Ferrari–Canny L1 measure ε on the grasp wrench space.

Each contact's friction cone is linearised as an m-edge pyramid of unit-normal-force primitive
forces; a force f at contact p gives the wrench (f, (p − c) × f / ρ), with c the cloud's
centroid and ρ its largest distance from c (CONTRACT.md), so torques and forces are comparable.
The grasp wrench space is the convex hull of all primitive wrenches (scipy's Qhull); ε is the
distance from the origin to its nearest facet, 0 when the origin is not strictly inside (no
force closure) or the hull is flat (two point contacts cannot resist every wrench).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
EDGES = 8
#: Points a flat pad's contact patch is sampled at (on a circle of the pad's radius).
PAD_POINTS = 4


def tangent_basis(normals: Array) -> tuple[Array, Array]:
    helper = np.where(np.abs(normals[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    t1 = np.cross(normals, helper)
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    return t1, np.cross(normals, t1)


def primitive_wrenches(
    positions: Array,
    normals_out: Array,
    friction: float,
    centre: Array,
    scale: float,
    edges: int = EDGES,
) -> Array:
    """(n_contacts · edges, 6) primitive wrenches; forces push into the surface (−normal)."""
    inward = -normals_out / np.linalg.norm(normals_out, axis=1, keepdims=True)
    t1, t2 = tangent_basis(inward)
    angles = 2 * np.pi * np.arange(edges) / edges
    forces = inward[:, None, :] + friction * (
        np.cos(angles)[None, :, None] * t1[:, None, :]
        + np.sin(angles)[None, :, None] * t2[:, None, :]
    )  # (n, edges, 3)
    arms = (positions - centre)[:, None, :] / scale
    torques = np.cross(arms, forces)
    return np.concatenate([forces, torques], axis=2).reshape(-1, 6)


@dataclass(frozen=True)
class ContactModel:
    """How contacts become wrenches: Coulomb `friction`, torques about `centre_object` [m]
    divided by `scale_m`, and fingertips either points (`pad_radius_m` 0: hard fingers with
    friction) or flat pads whose patch is sampled at `PAD_POINTS` points that far around the
    contact — what lets two parallel jaws hold anything (two point contacts cannot resist a
    twist about the line between them)."""

    friction: float
    centre_object: Array
    scale_m: float
    pad_radius_m: float = 0.0

    def per_contact(self, edges: int = EDGES) -> int:
        return edges * (PAD_POINTS if self.pad_radius_m > 0 else 1)

    def wrenches(self, positions: Array, normals_out: Array, edges: int = EDGES) -> Array:
        """(n, per_contact, 6) primitive wrenches of n contacts, contact-major."""
        positions = np.asarray(positions, float).reshape(-1, 3)
        normals_out = np.asarray(normals_out, float).reshape(-1, 3)
        n = len(positions)
        if self.pad_radius_m > 0:
            t1, t2 = tangent_basis(normals_out)
            angles = 2 * np.pi * np.arange(PAD_POINTS) / PAD_POINTS
            ring = (
                np.cos(angles)[None, :, None] * t1[:, None]
                + np.sin(angles)[None, :, None] * t2[:, None]
            )
            positions = (positions[:, None] + self.pad_radius_m * ring).reshape(-1, 3)
            normals_out = np.repeat(normals_out, PAD_POINTS, axis=0)
        w = primitive_wrenches(
            positions, normals_out, self.friction, self.centre_object, self.scale_m, edges
        )
        return w.reshape(n, -1, 6)

    def epsilon(self, positions: Array, normals_out: Array) -> float:
        """ε of a grasp with these contacts (8-edge pyramids)."""
        return epsilon_of(self.wrenches(positions, normals_out).reshape(-1, 6))


def epsilon_of(wrenches: Array) -> float:
    """Ferrari–Canny ε of a set of primitive wrenches (0 without force closure)."""
    from scipy.spatial import ConvexHull, QhullError

    if np.linalg.matrix_rank(wrenches, tol=1e-9) < 6:
        return 0.0
    try:
        hull = ConvexHull(wrenches)
    except QhullError:
        return 0.0
    offsets = hull.equations[:, -1]  # normal · x + offset ≤ 0 inside; unit normals
    if np.any(offsets >= -1e-12):
        return 0.0
    return float(-offsets.max())


DIRECTIONS = np.random.default_rng(6).normal(size=(256, 6))
DIRECTIONS /= np.linalg.norm(DIRECTIONS, axis=1, keepdims=True)


def support_epsilon(wrenches: Array) -> float:
    """A fast upper bound of ε for ranking: min over 256 fixed directions u of max_j u·w_j.

    ε is the minimum of the support function over *all* unit directions; sampling some of them
    over-estimates it, and a negative value proves the origin is outside (no force closure).
    Microseconds, against milliseconds for a 6-D hull.
    """
    return float((wrenches @ DIRECTIONS.T).max(axis=0).min())


def hull_facets(wrenches: Array) -> tuple[Array, Array, NDArray[np.int64]] | None:
    """(unit normals (F, 6), distances from the origin (F,), vertex indices (F, 6)) of the
    wrench-space hull, or None when it is flat; ε is the smallest distance when all are > 0."""
    from scipy.spatial import ConvexHull, QhullError

    if np.linalg.matrix_rank(wrenches, tol=1e-9) < 6:
        return None
    try:
        hull = ConvexHull(wrenches)
    except QhullError:
        return None
    return hull.equations[:, :6], -hull.equations[:, 6], hull.simplices


def epsilon(
    positions: Array,
    normals_out: Array,
    friction: float,
    centre: Array,
    scale: float,
    edges: int = EDGES,
) -> float:
    return epsilon_of(primitive_wrenches(positions, normals_out, friction, centre, scale, edges))
