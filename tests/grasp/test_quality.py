"""Ferrari–Canny ε on analytic cases, cross-checked against the support function."""

from __future__ import annotations

import numpy as np
import pytest
from nlmanip_grasp_icr.quality import (
    ContactModel,
    epsilon,
    epsilon_of,
    primitive_wrenches,
    support_epsilon,
)

CENTRE = np.zeros(3)


def tetrahedron() -> np.ndarray:
    v = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], float)
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def rotation(seed: int) -> np.ndarray:
    q, _ = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    return q * np.sign(np.linalg.det(q))


def test_symmetric_tetrahedral_grasp_is_force_closure() -> None:
    p = tetrahedron()  # on the unit sphere: outward normals are the positions
    eps = epsilon(p, p, 0.5, CENTRE, 1.0)
    assert eps > 0.05


def test_epsilon_is_the_support_function_minimum() -> None:
    # ε = min over unit directions u of max_j u·w_j: dense sampling approaches it from above
    p = tetrahedron()
    w = primitive_wrenches(p, p, 0.5, CENTRE, 1.0)
    eps = epsilon_of(w)
    u = np.random.default_rng(0).normal(size=(200_000, 6))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    sampled = float((w @ u.T).max(axis=0).min())
    assert eps <= sampled + 1e-9
    assert sampled < eps * 1.25
    assert support_epsilon(w) >= eps - 1e-9  # the ranking bound never under-estimates


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_epsilon_does_not_depend_on_the_frame(seed: int) -> None:
    p = tetrahedron()
    r = rotation(seed)
    # with 8-edge pyramids the polyhedral cone turns with the tangent basis: close, not equal
    a = epsilon(p, p, 0.5, CENTRE, 1.0)
    b = epsilon(p @ r.T, p @ r.T, 0.5, CENTRE, 1.0)
    assert b == pytest.approx(a, rel=0.08)


def test_more_friction_is_never_worse() -> None:
    p = tetrahedron()
    values = [epsilon(p, p, mu, CENTRE, 1.0) for mu in (0.2, 0.4, 0.6, 0.8)]
    assert values == sorted(values)


def test_two_point_contacts_are_never_force_closure() -> None:
    p = np.array([[1.0, 0, 0], [-1.0, 0, 0]])
    assert epsilon(p, p, 1.0, CENTRE, 1.0) == 0.0


def test_contacts_all_on_one_side_are_not_force_closure() -> None:
    # four fingers pressing on a sphere's top cap only: nothing pushes back up
    angles = np.linspace(0, 2 * np.pi, 4, endpoint=False)
    p = np.stack([0.4 * np.cos(angles), 0.4 * np.sin(angles), np.full(4, 0.9)], 1)
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    assert epsilon(p, p, 0.5, CENTRE, 1.0) == 0.0


def test_frictionless_grasps_need_seven_contacts() -> None:
    p = tetrahedron()
    assert epsilon(p, p, 0.0, CENTRE, 1.0) == 0.0


def test_two_opposed_pads_hold_what_two_points_cannot() -> None:
    p = np.array([[0.03, 0, 0], [-0.03, 0, 0]])
    n = p / 0.03
    points = ContactModel(0.5, CENTRE, 0.05)
    pads = ContactModel(0.5, CENTRE, 0.05, pad_radius_m=0.008)
    assert points.epsilon(p, n) == 0.0
    assert pads.epsilon(p, n) > 0.0
    assert pads.wrenches(p, n).shape == (2, pads.per_contact(), 6)
