"""The eleven relations as semantic fields (paper §3.3, Fig. 6), in the viewer's frame.

Directional relations put a Gaussian beside the reference: its mean one gap beyond the
reference's extent plus the active object's along the direction, its spread along the direction
from both objects' sizes and across it from the reference's, so the active object stays in the
reference's band. `on` / `inside_of` use the reference's support surface (a tray's floor, a
mug's bottom); `above` holds the object over the reference; `close_to` / `far_from` are radial.
"""

from __future__ import annotations

import numpy as np

from nlmanip.errors import NotExecutable, UnknownRelation
from nlmanip.stages.parse import RELATIONS
from nlmanip.stages.spatial import Placement, SemanticField, SpatialModel, Viewpoint

#: Clearance between the active object and the reference [m].
GAP_M = 0.04
#: Height the held object's bottom clears the reference's top by, for `above` [m].
ABOVE_CLEARANCE_M = 0.08
#: `far_from` starts here [m] beyond both objects (CONTRACT: over 35 cm).
FAR_M = 0.45

_DIRECTIONS = {
    "left_of": ("left", 1.0),
    "right_of": ("left", -1.0),
    "behind": ("forward", 1.0),
    "in_front_of": ("forward", -1.0),
}


def _cov(
    d: np.ndarray, sigma_along: float, sigma_across: float
) -> tuple[tuple[float, float], tuple[float, float]]:
    perp = np.array([-d[1], d[0]])
    c = sigma_along**2 * np.outer(d, d) + sigma_across**2 * np.outer(perp, perp)
    return ((float(c[0, 0]), float(c[0, 1])), (float(c[1, 0]), float(c[1, 1])))


class GaussianSpatialModel(SpatialModel):
    """Semantic fields as multivariate Gaussians (radial for close_to / far_from)."""

    def field(
        self,
        relation: str,
        reference: Placement,
        active: Placement,
        viewer: Viewpoint,
        table_top_z: float,
    ) -> SemanticField:
        c = reference.center_xy
        rest_z = reference.pose.position[2]  # beside the reference: on what it stands on
        if relation in _DIRECTIONS:
            axis, sign = _DIRECTIONS[relation]
            d = sign * (viewer.left if axis == "left" else viewer.forward)
            perp = np.array([-d[1], d[0]])
            reach = reference.reach_along(d) + active.reach_along(d)
            mean = c + d * (reach + GAP_M)
            along = 0.5 * GAP_M + 0.15 * reach
            across = max(0.02, 0.4 * reference.reach_along(perp))
            return SemanticField(
                relation, reference.object_id, _xy(mean), _cov(d, along, across), rest_z
            )
        if relation in ("close_to", "far_from"):
            # close: just off the reference's narrow side; far: beyond both objects' full size
            near = min(reference.extent.half_size_xy) + min(active.extent.half_size_xy) + 0.03
            radius = reference.extent.radius_xy + active.extent.radius_xy
            r0, sigma = (near, 0.03) if relation == "close_to" else (radius + FAR_M, 0.08)
            eye = ((1.0, 0.0), (0.0, 1.0))
            return SemanticField(
                relation, reference.object_id, _xy(c), eye, rest_z, True, r0, sigma
            )
        if relation in ("on", "inside_of"):
            (x0, y0), (x1, y1) = reference.extent.support_min_xy, reference.extent.support_max_xy
            hx, hy = active.extent.half_size_xy
            sx = max(0.005, ((x1 - x0) / 2 - hx) / 2)
            sy = max(0.005, ((y1 - y0) / 2 - hy) / 2)
            r = reference.pose.matrix()[:2, :2]
            spread = r @ np.diag([sx**2, sy**2]) @ r.T
            mean = reference.support_center_xy()
            return SemanticField(
                relation, reference.object_id, _xy(mean), _pair(spread), reference.support_z
            )
        if relation == "above":
            s = max(0.01, 0.25 * min(reference.extent.half_size_xy))
            z = reference.top_z + ABOVE_CLEARANCE_M - active.extent.aabb_min[2]
            round_ = ((s * s, 0.0), (0.0, s * s))
            return SemanticField(relation, reference.object_id, _xy(c), round_, z, resting=False)
        if relation in ("below", "under"):
            underside = reference.pose.position[2] + reference.extent.clearance_z
            room = underside - table_top_z
            if room < active.extent.height + 0.01:
                if room < -0.005:  # the table itself: it is what everything stands on
                    hint = " (nothing goes under what the objects stand on)"
                elif room < 0.01:
                    hint = (
                        " (it stands on the table: only something on legs or panels, such as a "
                        "shelf, has room under it)"
                    )
                else:
                    hint = ""
                raise NotExecutable(
                    f"there is no room under {reference.object_id}: "
                    f"{room * 100:.0f} cm of clearance over the table, {active.object_id} needs "
                    f"{active.extent.height * 100 + 1:.0f} cm{hint}"
                )
            s = max(0.01, 0.25 * min(reference.extent.half_size_xy))
            return SemanticField(
                relation, reference.object_id, _xy(c), ((s * s, 0.0), (0.0, s * s)), table_top_z
            )
        raise UnknownRelation(relation, RELATIONS)


def _xy(v: np.ndarray) -> tuple[float, float]:
    return (float(v[0]), float(v[1]))


def _pair(m: np.ndarray) -> tuple[tuple[float, float], tuple[float, float]]:
    return ((float(m[0, 0]), float(m[0, 1])), (float(m[1, 0]), float(m[1, 1])))
