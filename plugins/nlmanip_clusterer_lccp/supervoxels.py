"""Supervoxels in the spirit of VCCS (Papon et al., CVPR 2013), vectorised over numpy/scipy.

Points are voxelised at the voxel resolution — separately per normal direction, so the two faces
of a blade 4 mm thick do not share a voxel — and voxels are linked to their neighbours. Seeds are
placed on a grid at the seed resolution and supervoxels grow from them over the voxel graph only
(flow-constrained, as in VCCS), each voxel joining the seed closest in a distance that mixes
space and normal direction. Growth is a multi-source Dijkstra (scipy, C speed), repeated a few
times with re-centred seeds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra
from scipy.spatial import cKDTree

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: VCCS's weights: normal difference counts more than distance on a smooth object surface.
SPATIAL_IMPORTANCE = 0.4
NORMAL_IMPORTANCE = 1.0
_ITERATIONS = 3


@dataclass(frozen=True)
class Supervoxels:
    """`label_of_point` (N,) supervoxel ids; per supervoxel `centroids` (S, 3) [m] and unit
    `normals` (S, 3); `edges` (E, 2) adjacent supervoxel pairs (i < j)."""

    label_of_point: IntArray
    centroids: Array
    normals: Array
    sizes: IntArray
    edges: IntArray

    def __len__(self) -> int:
        return len(self.centroids)


def _normal_bin(normals: Array) -> IntArray:
    axis = np.argmax(np.abs(normals), axis=1)
    sign = normals[np.arange(len(normals)), axis] > 0
    return (axis * 2 + sign).astype(np.int64)


def _group(keys: NDArray[np.int64]) -> tuple[IntArray, int]:
    _, inverse = np.unique(keys, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    return inverse.astype(np.int64), int(inverse.max()) + 1


def _means(index: IntArray, count: int, values: Array) -> Array:
    sums = np.zeros((count, values.shape[1]))
    np.add.at(sums, index, values)
    sizes = np.bincount(index, minlength=count)[:, None]
    return sums / np.maximum(sizes, 1)


def _unit(v: Array) -> Array:
    return v / np.maximum(np.linalg.norm(v, axis=1, keepdims=True), 1e-12)


def supervoxels(points: Array, normals: Array, voxel_m: float, seed_m: float) -> Supervoxels:
    # 1. voxels, split by normal direction
    cells = np.floor(points / voxel_m).astype(np.int64)
    voxel_of_point, n_vox = _group(np.column_stack([cells, _normal_bin(normals)]))
    v_centroid = _means(voxel_of_point, n_vox, points)
    v_normal = _unit(_means(voxel_of_point, n_vox, normals))
    v_size = np.bincount(voxel_of_point, minlength=n_vox)

    # 2. voxel adjacency: neighbouring cells, not facing away from each other
    pairs = cKDTree(v_centroid).query_pairs(1.8 * voxel_m, output_type="ndarray")
    facing = np.einsum("ij,ij->i", v_normal[pairs[:, 0]], v_normal[pairs[:, 1]]) > -0.2
    pairs = pairs[facing]
    gap = np.linalg.norm(v_centroid[pairs[:, 0]] - v_centroid[pairs[:, 1]], axis=1) / seed_m
    turn = 1.0 - np.einsum("ij,ij->i", v_normal[pairs[:, 0]], v_normal[pairs[:, 1]])
    cost = np.sqrt(SPATIAL_IMPORTANCE * gap**2 + NORMAL_IMPORTANCE * turn**2) + 1e-9
    graph = coo_matrix((cost, (pairs[:, 0], pairs[:, 1])), shape=(n_vox, n_vox)).tocsr()

    # 3. seeds: the voxel nearest the middle of each seed cell (per normal direction)
    seed_cells = np.floor(v_centroid / seed_m).astype(np.int64)
    cell_of_voxel, n_cells = _group(np.column_stack([seed_cells, _normal_bin(v_normal)]))
    cell_centre = _means(cell_of_voxel, n_cells, v_centroid)
    seeds = _nearest_per_group(cell_of_voxel, n_cells, v_centroid, cell_centre)

    # 4. flow-constrained growth, re-centring the seeds each round
    for _ in range(_ITERATIONS):
        _, _, sources = dijkstra(
            graph, directed=False, indices=seeds, min_only=True, return_predecessors=True
        )
        owner = np.searchsorted(np.sort(seeds), sources)  # unreached voxels get their own below
        order = np.argsort(seeds)
        label = np.where(sources >= 0, order[np.clip(owner, 0, len(seeds) - 1)], -1)
        label = _orphans_as_own(label)
        n_sv = int(label.max()) + 1
        centre = _means(label, n_sv, v_centroid)
        seeds = _nearest_per_group(label, n_sv, v_centroid, centre)

    label_of_point = label[voxel_of_point]
    n_sv = int(label.max()) + 1
    weights = v_size.astype(float)[:, None]
    sums = np.zeros((n_sv, 3))
    np.add.at(sums, label, v_centroid * weights)
    sizes = np.bincount(label_of_point, minlength=n_sv)
    centroids = sums / np.maximum(sizes, 1)[:, None]
    nsum = np.zeros((n_sv, 3))
    np.add.at(nsum, label, v_normal * weights)
    sv_edges = np.sort(label[pairs], axis=1)
    sv_edges = np.unique(sv_edges[sv_edges[:, 0] != sv_edges[:, 1]], axis=0)
    return Supervoxels(label_of_point, centroids, _unit(nsum), sizes, sv_edges)


def _nearest_per_group(group: IntArray, count: int, positions: Array, centres: Array) -> IntArray:
    """For each group, the member whose position is nearest the group's centre."""
    d = np.linalg.norm(positions - centres[group], axis=1)
    order = np.lexsort((d, group))
    first = np.searchsorted(group[order], np.arange(count))
    return order[first[first < len(order)]]


def _orphans_as_own(label: IntArray) -> IntArray:
    """Voxels no seed reached (an isolated blob) become supervoxels of their own, renumbered."""
    out = label.copy()
    orphans = np.flatnonzero(out < 0)
    out[orphans] = out.max() + 1 + np.arange(len(orphans))
    _, dense = np.unique(out, return_inverse=True)
    return dense.reshape(-1).astype(np.int64)
