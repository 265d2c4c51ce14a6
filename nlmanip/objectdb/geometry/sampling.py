"""Evenly spaced surface samples with outward normals: Poisson-disk by sample elimination.

Candidates are drawn uniformly by area on every part, those buried inside another part are
dropped (parts overlap where they join), and the rest are thinned to the requested count by
weighted sample elimination (Yuksel, "Sample Elimination for Generating Poisson Disk Sample
Sets", 2015): repeatedly remove the candidate most crowded by its neighbours. Deterministic for a
given seed. Each sample keeps the index of the part it lies on — the construction ground truth.
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from nlmanip.objectdb.geometry.mesh import Array, Mesh

#: Candidates drawn per final sample; Yuksel uses 3–5.
_OVERSAMPLE = 5
#: Yuksel's weight exponent.
_ALPHA = 8.0


@dataclass(frozen=True)
class SurfaceSamples:
    """`points` (N, 3) [m] and outward unit `normals` (N, 3) in the mesh frame; `part` (N,)."""

    points: Array
    normals: Array
    part: NDArray[np.int64]


def inside(points: Array, piece: Mesh, margin: float = 1e-4) -> NDArray[np.bool_]:
    """Which `points` lie strictly inside the convex `piece` (deeper than `margin`)."""
    a = piece.vertices[piece.faces[:, 0]]
    n = piece.face_normals()
    depth = (points @ n.T) - np.einsum("ij,ij->i", n, a)
    return np.all(depth < -margin, axis=1)


def sample_surface(parts: list[Mesh], count: int, seed: int = 0) -> SurfaceSamples:
    """`count` evenly spaced samples on the outer surface of the union of `parts`."""
    rng = np.random.default_rng(seed)
    areas = [float(p.triangle_areas().sum()) for p in parts]
    total = sum(areas)
    pts, nrm, owner = [], [], []
    drawn = 0
    for index, (mesh, area) in enumerate(zip(parts, areas, strict=True)):
        n = max(8, round(count * _OVERSAMPLE * area / total))
        p, q = _uniform(mesh, n, rng)
        drawn += n
        keep = np.ones(len(p), bool)
        for other_index, other in enumerate(parts):
            if other_index != index:
                for piece in other.convex_pieces():
                    keep &= ~inside(p, piece)
        pts.append(p[keep])
        nrm.append(q[keep])
        owner.append(np.full(int(keep.sum()), index))
    points, normals, owners = np.concatenate(pts), np.concatenate(nrm), np.concatenate(owner)
    outer_area = total * len(points) / drawn  # the buried share of the surface is gone
    chosen = eliminate(points, min(count, len(points)), outer_area)
    return SurfaceSamples(points[chosen], normals[chosen], owners[chosen])


def _uniform(mesh: Mesh, n: int, rng: np.random.Generator) -> tuple[Array, Array]:
    areas = mesh.triangle_areas()
    faces = rng.choice(len(areas), size=n, p=areas / areas.sum())
    u, v = rng.random(n), rng.random(n)
    flip = u + v > 1
    u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
    a, b, c = (mesh.vertices[mesh.faces[faces, i]] for i in range(3))
    points = a + u[:, None] * (b - a) + v[:, None] * (c - a)
    return points, mesh.face_normals()[faces]


def eliminate(points: Array, count: int, area: float) -> NDArray[np.int64]:
    """Indices of `count` points kept by weighted sample elimination over a surface of `area`."""
    from scipy.spatial import cKDTree

    n = len(points)
    if count >= n:
        return np.arange(n)
    r_max = np.sqrt(area / (2 * np.sqrt(3) * count))
    pairs = cKDTree(points).query_pairs(2 * r_max, output_type="ndarray")
    d = np.linalg.norm(points[pairs[:, 0]] - points[pairs[:, 1]], axis=1)
    w = (1 - d / (2 * r_max)) ** _ALPHA
    weights = np.bincount(pairs[:, 0], w, n) + np.bincount(pairs[:, 1], w, n)
    # neighbour lists in CSR form, each pair listed from both ends
    ends = np.concatenate([pairs, pairs[:, ::-1]])
    pair_w = np.concatenate([w, w])
    order = np.argsort(ends[:, 0], kind="stable")
    starts = np.searchsorted(ends[order, 0], np.arange(n + 1))
    neighbours, neighbour_w = ends[order, 1], pair_w[order]
    alive = np.ones(n, bool)
    heap = [(-weights[i], i) for i in range(n)]
    heapq.heapify(heap)
    remaining = n
    while remaining > count:
        neg_w, i = heapq.heappop(heap)
        if not alive[i] or -neg_w != weights[i]:
            continue  # stale entry
        alive[i] = False
        remaining -= 1
        for k in range(starts[i], starts[i + 1]):
            j = neighbours[k]
            if alive[j]:
                weights[j] -= neighbour_w[k]
                heapq.heappush(heap, (-weights[j], j))
    return np.flatnonzero(alive)
