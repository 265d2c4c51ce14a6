"""Locally Convex Connected Patches (Stein et al., CVPR 2014) over a supervoxel graph.

Each edge between adjacent supervoxels is classified, all edges at once:

* convexity: with d the vector between the centroids, the connection is convex when the source
  normal leans away from d at least as much as the target normal does; a concave connection is
  still accepted when the normals differ by less than the concavity tolerance;
* sanity criterion: when the normals' cross product is nearly parallel to d, "convex" is not
  defined for the pair (a step, not a fold), so the edge is rejected; the threshold rises with
  the normal angle along PCL's sigmoid;
* smoothness: a step between patches larger than their normals explain breaks the edge;
* extended (k-)convexity: a convex edge survives only if its two ends share at least k
  neighbours they are both convexly connected to.

Segments are the connected components over the surviving edges. Segments smaller than the
minimum size are merged into a neighbour: PCL takes the largest, which on small curved parts
(a thin cylinder broken up by the sanity criterion) folds the fragments across a concave
junction into the body; here a fragment joins the neighbour it shares the most convex-leaning
edges with, the largest only as a tie-break. Isolated small blobs, which PCL leaves alone (PCL
issue #1459), are merged into the nearest segment.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from nlmanip_clusterer_lccp.supervoxels import Supervoxels

IntArray = NDArray[np.int64]


@dataclass(frozen=True)
class LccpParameters:
    concavity_tolerance_deg: float = 10.0
    smoothness_threshold: float = 0.1
    k_factor: int = 1
    min_segment_points: int = 20
    use_sanity_criterion: bool = True
    use_smoothness_check: bool = True


@dataclass(frozen=True)
class LccpResult:
    """`segment_of_supervoxel` (S,) dense ids; `convex` (E,) per supervoxel edge."""

    segment_of_supervoxel: IntArray
    convex: NDArray[np.bool_]
    segments_before_merge: int


def _angle_deg(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    na = np.linalg.norm(a, axis=1)
    nb = np.linalg.norm(b, axis=1)
    cos = np.einsum("ij,ij->i", a, b) / np.maximum(na * nb, 1e-12)
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


def convex_edges(
    sv: Supervoxels, params: LccpParameters, voxel_m: float, seed_m: float
) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """(convex, leaning) per edge: LCCP's verdict, and the bare convexity criterion alone."""
    s, t = sv.edges[:, 0], sv.edges[:, 1]
    ns, nt = sv.normals[s], sv.normals[t]
    t_to_s = sv.centroids[s] - sv.centroids[t]
    normal_angle = _angle_deg(ns, nt)
    cross = np.cross(ns, nt)

    smooth = np.ones(len(s), bool)
    if params.use_smoothness_check:
        expected = np.linalg.norm(cross, axis=1) * seed_m
        step = np.minimum(
            np.abs(np.einsum("ij,ij->i", t_to_s, ns)), np.abs(np.einsum("ij,ij->i", -t_to_s, nt))
        )
        smooth = step <= expected + params.smoothness_threshold * voxel_m

    sane = np.ones(len(s), bool)
    if params.use_sanity_criterion:
        intersection = _angle_deg(cross, t_to_s)
        min_intersection = np.minimum(intersection, 180.0 - intersection)
        threshold = 60.0 / (1.0 + np.exp(-0.25 * (normal_angle - 25.0)))
        # Nearly parallel normals make the cross product meaningless, not a step: keep those.
        degenerate = np.linalg.norm(cross, axis=1) < 1e-6
        sane = (min_intersection >= threshold) | degenerate

    leaning = (_angle_deg(t_to_s, ns) - _angle_deg(t_to_s, nt) <= 0) | (
        normal_angle < params.concavity_tolerance_deg
    )
    return leaning & sane & smooth, leaning


def k_convex(edges: IntArray, convex: NDArray[np.bool_], n: int, k: int) -> NDArray[np.bool_]:
    """Keep a convex edge only if its ends share ≥ k common convexly connected neighbours."""
    if k <= 0:
        return convex
    e = edges[convex]
    ones = np.ones(len(e))
    adjacency = coo_matrix((ones, (e[:, 0], e[:, 1])), shape=(n, n)).tocsr()
    adjacency = adjacency + adjacency.T
    common = adjacency @ adjacency
    counts = np.asarray(common[edges[:, 0], edges[:, 1]]).reshape(-1)
    return convex & (counts >= k)


def lccp(sv: Supervoxels, params: LccpParameters, voxel_m: float, seed_m: float) -> LccpResult:
    n = len(sv)
    convex, leaning = convex_edges(sv, params, voxel_m, seed_m)
    valid = k_convex(sv.edges, convex, n, params.k_factor)
    e = sv.edges[valid]
    graph = coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n, n))
    count, segment = connected_components(graph, directed=False)
    merged = _merge_small(segment.astype(np.int64), sv, params.min_segment_points, leaning)
    return LccpResult(merged, convex, int(count))


def _merge_small(
    segment: IntArray,
    sv: Supervoxels,
    min_points: int,
    leaning: NDArray[np.bool_] | None = None,
) -> IntArray:
    """Fold segments under `min_points` into a neighbour (see the module docstring)."""
    affinity = np.ones(len(sv.edges)) if leaning is None else leaning.astype(float)
    seg = segment.copy()
    while True:
        ids, inverse = np.unique(seg, return_inverse=True)
        seg = inverse.reshape(-1).astype(np.int64)
        points = np.bincount(seg, weights=sv.sizes, minlength=len(ids))
        small = np.flatnonzero(points < min_points)
        if len(small) == 0 or len(ids) == 1:
            return seg
        target = int(small[np.argmin(points[small])])
        members = seg == target
        s, t = seg[sv.edges[:, 0]], seg[sv.edges[:, 1]]
        out_of = s == target
        into_ = t == target
        touching = np.concatenate([t[out_of], s[into_]])
        weight = np.concatenate([affinity[out_of], affinity[into_]])
        keep = touching != target
        touching, weight = touching[keep], weight[keep]
        if len(touching):
            score = np.bincount(touching, weight, len(ids))
            best = np.flatnonzero(score == score[touching].max())
            candidates = np.intersect1d(best, touching)
            into = int(candidates[np.argmax(points[candidates])])
        else:  # an isolated blob: join the segment whose nearest supervoxel is closest
            centre = sv.centroids[members].mean(axis=0)
            others = ~members
            d = np.linalg.norm(sv.centroids[others] - centre, axis=1)
            into = int(seg[others][np.argmin(d)])
        seg[members] = into
