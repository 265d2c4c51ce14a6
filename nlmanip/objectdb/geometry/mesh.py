"""Closed triangle meshes from primitives, in numpy: what the object designs are built from.

Every primitive is watertight with outward (counter-clockwise) faces and also reports the convex
pieces it is made of — itself for a box or cylinder, trapezoidal prisms for a tube — because the
simulator collides moving concave meshes as their convex hulls and point-in-solid tests, mass
properties and collision shapes are all simple on convex pieces.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Mesh:
    """A closed triangle mesh: `vertices` (V, 3) [m], `faces` (F, 3) vertex indices, CCW outward.

    `pieces` are convex meshes whose union is this solid (a convex mesh lists itself).
    """

    vertices: Array
    faces: NDArray[np.int64]
    pieces: tuple[Mesh, ...] = field(default=(), repr=False)

    def convex_pieces(self) -> tuple[Mesh, ...]:
        return self.pieces or (self,)

    def transformed(self, rotation: Array, translation: Array) -> Mesh:
        """This mesh moved by x ↦ R x + t (R a proper rotation, so winding is kept)."""
        moved = self.vertices @ np.asarray(rotation, float).T + np.asarray(translation, float)
        pieces = tuple(p.transformed(rotation, translation) for p in self.pieces)
        return Mesh(moved, self.faces, pieces)

    def triangle_areas(self) -> Array:
        a, b, c = (self.vertices[self.faces[:, i]] for i in range(3))
        return 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)

    def face_normals(self) -> Array:
        a, b, c = (self.vertices[self.faces[:, i]] for i in range(3))
        n = np.cross(b - a, c - a)
        return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-18)

    def volume(self) -> float:
        a, b, c = (self.vertices[self.faces[:, i]] for i in range(3))
        return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)

    def is_watertight(self) -> bool:
        """Every edge shared by exactly two faces, once in each direction."""
        edges = np.concatenate(
            [self.faces[:, [0, 1]], self.faces[:, [1, 2]], self.faces[:, [2, 0]]]
        )
        directed = {tuple(e) for e in edges.tolist()}
        if len(directed) != len(edges):
            return False
        return all((b, a) in directed for a, b in directed)


def concatenate(meshes: list[Mesh]) -> Mesh:
    offsets = np.cumsum([0] + [len(m.vertices) for m in meshes[:-1]])
    vertices = np.concatenate([m.vertices for m in meshes])
    faces = np.concatenate([m.faces + o for m, o in zip(meshes, offsets, strict=True)])
    return Mesh(vertices, faces, tuple(p for m in meshes for p in m.convex_pieces()))


# --- rotations ----------------------------------------------------------------------------------


def axis_rotation(axis: str) -> Array:
    """Rotation taking +z to the named axis ("x", "y", "z", "-x", ...)."""
    sign = -1.0 if axis.startswith("-") else 1.0
    name = axis.lstrip("-")
    if name == "z":
        return np.diag([1.0, sign, sign])
    if name == "x":
        return np.array([[0, 0, sign], [0, 1, 0], [-sign, 0, 0]], float)
    return np.array([[1, 0, 0], [0, 0, sign], [0, -sign, 0]], float)


def rotation_about(axis: Array, angle_rad: float) -> Array:
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle_rad) * kx + (1 - np.cos(angle_rad)) * kx @ kx


# --- primitives ---------------------------------------------------------------------------------


def box(size: tuple[float, float, float], center: tuple[float, float, float] = (0, 0, 0)) -> Mesh:
    sx, sy, sz = (s / 2 for s in size)
    v = np.array(
        [[x, y, z] for x in (-sx, sx) for y in (-sy, sy) for z in (-sz, sz)], float
    ) + np.asarray(center, float)
    f = np.array(
        [
            [0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5],  # -x, +x
            [0, 4, 5], [0, 5, 1], [2, 3, 7], [2, 7, 6],  # -y, +y
            [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3],  # -z, +z
        ]
    )  # fmt: skip
    return Mesh(v, f)


def frustum(
    r_bottom: float,
    r_top: float,
    length: float,
    axis: str = "z",
    center: tuple[float, float, float] = (0, 0, 0),
    segments: int = 32,
    phase: float = 0.0,
) -> Mesh:
    """A (truncated) cone along `axis`, centred at `center`; r_top == r_bottom is a cylinder."""
    theta = phase + 2 * np.pi * np.arange(segments) / segments
    ring = np.stack([np.cos(theta), np.sin(theta), np.zeros(segments)], axis=1)
    bottom = ring * r_bottom + [0, 0, -length / 2]
    top = ring * r_top + [0, 0, length / 2]
    v = np.concatenate([bottom, top, [[0, 0, -length / 2], [0, 0, length / 2]]])
    i = np.arange(segments)
    j = (i + 1) % segments
    cb, ct = 2 * segments, 2 * segments + 1
    faces = np.concatenate(
        [
            np.stack([i, j, j + segments], 1),
            np.stack([i, j + segments, i + segments], 1),
            np.stack([np.full(segments, cb), j, i], 1),
            np.stack([np.full(segments, ct), i + segments, j + segments], 1),
        ]
    )
    return Mesh(v, faces).transformed(axis_rotation(axis), np.asarray(center, float))


def cylinder(
    radius: float,
    length: float,
    axis: str = "z",
    center: tuple[float, float, float] = (0, 0, 0),
    segments: int = 32,
    phase: float = 0.0,
) -> Mesh:
    return frustum(radius, radius, length, axis, center, segments, phase)


def tube(
    r_outer: float,
    r_inner: float,
    length: float,
    axis: str = "z",
    center: tuple[float, float, float] = (0, 0, 0),
    segments: int = 32,
    taper: float = 0.0,
) -> Mesh:
    """A hollow cylinder (wall of a mug or glass); `taper` widens the top by that many metres.

    Its convex pieces are the `segments` trapezoidal prisms of the wall.
    """
    theta = 2 * np.pi * np.arange(segments) / segments
    ring = np.stack([np.cos(theta), np.sin(theta), np.zeros(segments)], axis=1)
    z0, z1 = [0, 0, -length / 2], [0, 0, length / 2]
    ob, ot = ring * r_outer + z0, ring * (r_outer + taper) + z1
    ib, it = ring * r_inner + z0, ring * (r_inner + taper) + z1
    v = np.concatenate([ob, ot, ib, it])
    n = segments
    i = np.arange(n)
    j = (i + 1) % n
    faces = np.concatenate(
        [
            np.stack([i, j, j + n], 1), np.stack([i, j + n, i + n], 1),  # outer wall
            np.stack([i + 2 * n, j + 3 * n, j + 2 * n], 1),  # inner wall, facing inwards
            np.stack([i + 2 * n, i + 3 * n, j + 3 * n], 1),
            np.stack([i + n, j + n, j + 3 * n], 1),  # top
            np.stack([i + n, j + 3 * n, i + 3 * n], 1),
            np.stack([i, i + 2 * n, j + 2 * n], 1), np.stack([i, j + 2 * n, j], 1),  # bottom
        ]
    )  # fmt: skip
    pieces = tuple(
        convex_hull(np.array([ob[a], ob[b], ib[a], ib[b], ot[a], ot[b], it[a], it[b]]))
        for a, b in zip(i.tolist(), j.tolist(), strict=True)
    )
    rotation, shift = axis_rotation(axis), np.asarray(center, float)
    return Mesh(v, faces, pieces).transformed(rotation, shift)


def ellipsoid(
    radii: tuple[float, float, float],
    center: tuple[float, float, float] = (0, 0, 0),
    stacks: int = 12,
    slices: int = 24,
) -> Mesh:
    phi = np.pi * np.arange(1, stacks) / stacks
    theta = 2 * np.pi * np.arange(slices) / slices
    p, t = np.meshgrid(phi, theta, indexing="ij")
    ring = np.stack([np.sin(p) * np.cos(t), np.sin(p) * np.sin(t), np.cos(p)], -1).reshape(-1, 3)
    v = np.concatenate([[[0, 0, 1]], ring, [[0, 0, -1]]]) * np.asarray(radii, float)
    faces = []
    top, bottom = 0, len(v) - 1
    for s in range(stacks - 1):
        for k in range(slices):
            a = 1 + s * slices + k
            b = 1 + s * slices + (k + 1) % slices
            if s == 0:
                faces.append([top, a, b])
            if s == stacks - 2:
                faces.append([a, bottom, b])
            else:
                c, d = a + slices, b + slices
                faces += [[a, c, d], [a, d, b]]
    return Mesh(v + np.asarray(center, float), np.array(faces))


def dish(
    radii: tuple[float, float, float],
    thickness: float,
    center: tuple[float, float, float] = (0, 0, 0),
    stacks: int = 8,
    slices: int = 24,
) -> Mesh:
    """The lower half of an ellipsoid shell, open at the top (the bowl of a spoon).

    `center` is the centre of the rim plane. Its convex piece is the filled half-ellipsoid,
    which is what the simulator collides anyway.
    """
    a, b, c = radii
    phi = (np.pi / 2) * (1 + np.arange(stacks) / stacks)  # equator → just above the pole
    theta = 2 * np.pi * np.arange(slices) / slices
    p, t = np.meshgrid(phi, theta, indexing="ij")
    unit = np.stack([np.sin(p) * np.cos(t), np.sin(p) * np.sin(t), np.cos(p)], -1).reshape(-1, 3)
    outer = np.concatenate([unit * [a, b, c], [[0, 0, -c]]])
    inner_r = np.array([a - thickness, b - thickness, c - thickness])
    inner = np.concatenate([unit * inner_r, [[0, 0, -inner_r[2]]]])
    n_ring = stacks * slices
    v = np.concatenate([outer, inner]) + np.asarray(center, float)
    pole_o, pole_i, off = n_ring, 2 * n_ring + 1, n_ring + 1
    faces = []
    for s in range(stacks):
        for k in range(slices):
            i0 = s * slices + k
            i1 = s * slices + (k + 1) % slices
            if s + 1 < stacks:
                j0, j1 = i0 + slices, i1 + slices
                faces += [[i0, j1, i1], [i0, j0, j1]]  # outer, facing out
                faces += [[off + i0, off + i1, off + j1], [off + i0, off + j1, off + j0]]
            else:
                faces += [[i0, pole_o, i1], [off + i0, off + i1, pole_i]]
    for k in range(slices):  # the rim: an annulus joining outer and inner equators
        i0, i1 = k, (k + 1) % slices
        faces += [[i0, i1, off + i1], [i0, off + i1, off + i0]]
    hull = convex_hull(outer + np.asarray(center, float))
    return Mesh(v, np.array(faces), (hull,))


def half_cylinder(
    radius: float, length: float, center: tuple[float, float, float] = (0, 0, 0), segments: int = 16
) -> Mesh:
    """The upper half of a cylinder along x, flat face down (the crust of a loaf)."""
    theta = np.pi * np.arange(segments + 1) / segments
    arc = np.stack([np.zeros_like(theta), np.cos(theta) * radius, np.sin(theta) * radius], 1)
    shift = np.array([length / 2, 0.0, 0.0])
    front, back = arc + shift, arc - shift
    return convex_hull(np.concatenate([front, back])).transformed(
        np.eye(3), np.asarray(center, float)
    )


def convex_hull(points: Array) -> Mesh:
    """The convex hull of `points` as a closed mesh with outward faces."""
    from scipy.spatial import ConvexHull

    hull = ConvexHull(points)
    faces = hull.simplices.copy()
    centre = points[hull.vertices].mean(axis=0)
    a, b, c = (points[faces[:, i]] for i in range(3))
    outward = np.einsum("ij,ij->i", np.cross(b - a, c - a), a - centre) > 0
    faces[~outward] = faces[~outward][:, [0, 2, 1]]
    used = np.unique(faces)
    remap = -np.ones(len(points), int)
    remap[used] = np.arange(len(used))
    return Mesh(points[used].astype(float), remap[faces])
