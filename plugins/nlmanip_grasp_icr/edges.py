"""Contacts on convex edges: a fingertip resting on an edge pushes along any normal between
its two faces'.

A cloud sampled from a mesh gives each point its face's normal, so contacts built on the
points alone know only faces. A hexagonal screwdriver handle lying on a flat face then has no
grasp from above: its lower faces sit too close to the table for a 10 mm fingertip to touch
them, and its upper faces only push it down. A person pinches the two side edges, pushing
level. Where the faces give no grasp, the ICR planner therefore also offers contacts on the cloud's
convex edges, with normals blended between the two faces', so a level or slightly upward push
becomes possible there. Physics agrees: a sphere resting on an edge pushes along the line from
the edge to its centre.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from nlmanip.objectdb.ply import LabelledCloud

#: Two points this close with normals this far apart sit on either side of an edge [m, °].
NEIGHBOUR_M = 0.004
EDGE_DEG = 25.0
#: Share of the way from one face's normal to the other's for each offered contact. A
#: 4 mm spoon handle is pinched near its top edge with a mostly level push (0.25 or 0.75),
#: a hexagon's side edge midway (0.5).
BLENDS = (0.25, 0.5, 0.75)
#: Edge contacts are thinned to one per cell of this size and per normal bin [m].
CELL_M = 0.002


@dataclass(frozen=True)
class EdgedCloud:
    """`cloud`: the object's points followed by the edge contacts, in the object frame;
    `source` (N,): for each of its points, the original point it came from (a point of the
    original cloud is its own source), so regions can be reported on the object's cloud."""

    cloud: LabelledCloud
    source: NDArray[np.int64]

    def originals(self, indices: NDArray[np.int64]) -> NDArray[np.int64]:
        """The original cloud's points behind `indices` of `cloud` (sorted, no repeats)."""
        return np.unique(self.source[np.asarray(indices, np.int64)])


def plain(cloud: LabelledCloud) -> EdgedCloud:
    """`cloud` with no edge contacts."""
    return EdgedCloud(cloud, np.arange(len(cloud), dtype=np.int64))


def with_edge_contacts(cloud: LabelledCloud) -> EdgedCloud:
    """`cloud` with contacts on its convex edges between points of one label (A, E and F
    keep their borders: an edge contact takes the label its two faces share)."""
    pts, nrm, labels = cloud.points_object, cloud.normals_object, cloud.labels
    own = np.arange(len(pts), dtype=np.int64)
    pairs = cKDTree(pts).query_pairs(NEIGHBOUR_M, output_type="ndarray")
    if len(pairs) == 0:
        return plain(cloud)
    i, j = pairs[:, 0], pairs[:, 1]
    cos = np.einsum("ij,ij->i", nrm[i], nrm[j])
    gap = pts[j] - pts[i]
    # convex: each point lies behind the other's tangent plane (a groove's faces do not)
    convex = (np.einsum("ij,ij->i", gap, nrm[i]) < 0) & (np.einsum("ij,ij->i", gap, nrm[j]) > 0)
    # near-opposite normals are the two sides of a thin sheet, not an edge a tip rests on
    edge = (cos < np.cos(np.radians(EDGE_DEG))) & (cos > -0.5) & convex
    edge &= labels[i] == labels[j]
    i, j = i[edge], j[edge]
    if len(i) == 0:
        return plain(cloud)
    t = np.repeat(np.asarray(BLENDS), len(i))[:, None]
    a, b = np.tile(i, len(BLENDS)), np.tile(j, len(BLENDS))
    normals = (1.0 - t) * nrm[a] + t * nrm[b]
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    points = (1.0 - t) * pts[a] + t * pts[b]
    source = np.where(t[:, 0] < 0.5, a, b)
    cell = np.concatenate([np.floor(points / CELL_M), np.round(normals * 4.0)], axis=1)
    _, first = np.unique(cell, axis=0, return_index=True)
    first.sort()
    edged = LabelledCloud(
        np.concatenate([pts, points[first]]),
        np.concatenate([nrm, normals[first]]),
        np.concatenate([labels, labels[source[first]]]).astype(np.uint8),
    )
    return EdgedCloud(edged, np.concatenate([own, source[first]]))
