"""Scanned point clouds (a PLY with vertices and no faces) as objects: normals from open3d.

A scan has no faces to take normals from, so they are estimated (open3d: PCA over a hybrid
KD-tree neighbourhood, oriented consistently along a minimum spanning tree, then flipped to point
away from the centroid). The simulator needs a solid: the scan's convex hull serves as its
mesh and collision shape — enough for grasping a convex-ish object, said plainly to the user.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from nlmanip.errors import ObjectDBError

Array = NDArray[np.float64]


def read_scan(path: Path) -> Array:
    """Vertex positions of a PLY that has no faces (ASCII or binary little-endian)."""
    from nlmanip.objectdb.ply import read_ply

    try:
        return read_ply(path, require_labels=False, require_normals=False).points_object
    except ObjectDBError:
        raise
    except Exception as exc:  # malformed numbers inside a well-formed header
        raise ObjectDBError(f"unreadable scan: {exc}", str(path)) from exc


def is_scan(path: Path) -> bool:
    if path.suffix.lower() != ".ply":
        return False
    head = path.read_bytes()[:4096]
    end = head.find(b"end_header")
    return end > 0 and b"element face" not in head[:end]


def estimate_normals(points: Array) -> Array:
    import open3d as o3d

    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    spacing = float(np.median(np.asarray(cloud.compute_nearest_neighbor_distance())))
    cloud.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=4 * spacing, max_nn=30))
    cloud.orient_normals_consistent_tangent_plane(15)
    normals = np.asarray(cloud.normals)
    outward = np.einsum("ij,ij->i", points - points.mean(axis=0), normals)
    if (outward < 0).mean() > 0.5:
        normals = -normals
    return normals
