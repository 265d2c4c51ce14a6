"""`LccpClusterer`: supervoxels → LCCP segments → A/E/F proposals, scaled to the object."""

from __future__ import annotations

import time

import numpy as np

from nlmanip.errors import DegenerateCloud, UnknownKind
from nlmanip.objectdb.ply import LabelledCloud
from nlmanip.stages.labels import Clusterer, Segment, Segmentation
from nlmanip.stages.parse import OBJECT_KINDS
from nlmanip_clusterer_lccp.lccp import LccpParameters, lccp
from nlmanip_clusterer_lccp.refine import propose, split_rim
from nlmanip_clusterer_lccp.supervoxels import supervoxels

#: PCL's scene defaults (voxel 0.0075 m, seed 0.03 m) are for rooms; an object needs finer ones,
#: relative to its size and to the cloud's spacing.
VOXEL_PER_SPACING = 2.0
SEED_PER_DIAGONAL = 0.0
MIN_SEED_PER_VOXEL = 2.5


def resolutions(cloud: LabelledCloud) -> tuple[float, float]:
    """(voxel, seed) resolution [m] for `cloud`: from its point spacing and its size."""
    import open3d as o3d

    pts = cloud.points_object
    points = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(pts))
    spacing = float(np.median(np.asarray(points.compute_nearest_neighbor_distance())))
    voxel = VOXEL_PER_SPACING * spacing
    diagonal = float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0)))
    seed = max(SEED_PER_DIAGONAL * diagonal, MIN_SEED_PER_VOXEL * voxel)
    return voxel, seed


class LccpClusterer(Clusterer):
    """LCCP (Stein et al. 2014) on VCCS-style supervoxels, refined to A/E/F by kind."""

    name = "lccp"

    def segment(self, cloud: LabelledCloud, kind: str) -> Segmentation:
        start = time.perf_counter()
        if kind not in OBJECT_KINDS:
            raise UnknownKind(kind, OBJECT_KINDS)
        if len(cloud) < 2:
            raise DegenerateCloud(len(cloud), "segmenting needs at least two points")
        voxel, seed = resolutions(cloud)
        if not voxel > 0:  # most points coincide: there is no spacing to scale supervoxels by
            raise DegenerateCloud(len(cloud), "its points coincide")
        params = LccpParameters()
        sv = supervoxels(cloud.points_object, cloud.normals_object, voxel, seed)
        result = lccp(sv, params, voxel, seed)
        segment = result.segment_of_supervoxel[sv.label_of_point]
        if kind == "container":
            segment = split_rim(cloud.points_object, segment)
        _, segment = np.unique(segment, return_inverse=True)
        segment = segment.reshape(-1).astype(np.int64)
        labels = propose(cloud.points_object, segment, kind)
        segments = []
        for sid in range(int(segment.max()) + 1):
            members = cloud.points_object[segment == sid]
            centroid = tuple(float(c) for c in members.mean(axis=0))
            segments.append(Segment(sid, len(members), centroid, labels[sid], labels[sid]))  # type: ignore[arg-type]
        return Segmentation(
            segment_of_point=segment,
            segments=tuple(segments),
            clusterer=self.name,
            time_s=time.perf_counter() - start,
            details={
                "voxel_m": voxel,
                "seed_m": seed,
                "supervoxels": len(sv),
                "segments_before_merge": result.segments_before_merge,
                "convex_edges": int(result.convex.sum()),
                "edges": len(sv.edges),
            },
        )
