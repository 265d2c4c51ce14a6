"""Example third-party spatial model: each relation is a box beside the reference, uniform inside.

Boxes are axis-aligned in the viewer's frame (for the robot, the world's x and y), so `left_of`
is a box on the viewer's left of the reference whatever way the viewer faces. The field is the
box itself: weight 1 inside and 0 outside, samples uniform inside. It shows how a component can
bring its own `SemanticField` subclass; goal sampling, support and collision checks stay core.
`between` has two references (`reference_2`): its box lies along the line joining them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from nlmanip.errors import NotExecutable, UnknownRelation
from nlmanip.hookspecs import hookimpl
from nlmanip.stages.parse import RELATIONS
from nlmanip.stages.spatial import Array, Placement, SemanticField, SpatialModel, Viewpoint

if TYPE_CHECKING:
    from nlmanip.registry import ComponentRegistry

#: Clearance between the reference and a box beside it, and the depth of that box [m].
GAP_M, DEPTH_M = 0.04, 0.10
#: How high a held object's bottom passes over the reference's top, for `above` [m].
ABOVE_M = 0.08
#: `far_from` boxes start this far from the reference (the contract's end state: > 35 cm).
FAR_M = 0.40
#: Boxes are never thinner than this, so a degenerate object still gets a field [m].
MIN_HALF_M = 0.005

# relation → (unit direction in the viewer's frame: forward, left)
_SIDES = {"left_of": (0.0, 1.0), "right_of": (0.0, -1.0), "behind": (1.0, 0.0),
          "in_front_of": (-1.0, 0.0)}  # fmt: skip


@dataclass(frozen=True)
class BoxField(SemanticField):
    """A box of half sizes `half_fl` (along the viewer's forward, left) at `mean_xy`, seen
    from a viewer facing `yaw_rad`. `covariance_xy` is that of the uniform box, for code that
    only reads a spread."""

    half_fl: tuple[float, float] = (MIN_HALF_M, MIN_HALF_M)
    yaw_rad: float = 0.0

    def _axes(self) -> Array:
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        return np.array([[c, s], [-s, c]])  # rows: forward, left

    def weight(self, points_xy: Array) -> Array:
        d = np.atleast_2d(np.asarray(points_xy, float))[:, :2] - np.asarray(self.mean_xy)
        local = np.abs(d @ self._axes().T)
        inside = (local[:, 0] <= self.half_fl[0]) & (local[:, 1] <= self.half_fl[1])
        return inside.astype(np.float64)

    def sample(self, count: int, rng: np.random.Generator) -> Array:
        local = rng.uniform(-1.0, 1.0, (count, 2)) * np.asarray(self.half_fl)
        xy = np.asarray(self.mean_xy) + local @ self._axes()
        return np.column_stack([xy, np.full(count, self.z_m)])


class BoxSpatialModel(SpatialModel):
    """Relations as uniform boxes beside, on, over or around the reference."""

    def field(
        self,
        relation: str,
        reference: Placement,
        active: Placement,
        viewer: Viewpoint,
        table_top_z: float,
        reference_2: Placement | None = None,
    ) -> SemanticField:
        if relation not in RELATIONS:
            raise UnknownRelation(relation, RELATIONS)
        if relation == "between":
            if reference_2 is None:
                raise NotExecutable("'between' needs two reference objects")
            return self._between(reference, reference_2, active)
        axes = np.stack([viewer.forward, viewer.left])
        ref_half = np.array([reference.reach_along(a) for a in axes])
        act_half = np.array([active.reach_along(a) for a in axes])
        rest_z = reference.pose.position[2]
        if relation in _SIDES:
            side = np.asarray(_SIDES[relation])
            across = np.abs(side[::-1])  # the other viewer axis
            offset = ref_half @ np.abs(side) + act_half @ np.abs(side) + GAP_M + DEPTH_M / 2
            half = np.abs(side) * DEPTH_M / 2 + across * ref_half
            return self._box(relation, reference, viewer, side * offset, half, rest_z)
        if relation in ("close_to", "far_from"):
            # a square band around the reference: goal sampling drops the points on it
            reach = ref_half + act_half + (GAP_M + DEPTH_M if relation == "close_to" else FAR_M)
            return self._box(relation, reference, viewer, np.zeros(2), reach, rest_z)
        if relation in ("on", "inside_of"):
            (x0, y0), (x1, y1) = reference.extent.support_min_xy, reference.extent.support_max_xy
            room = min(x1 - x0, y1 - y0) / 2 - max(active.extent.half_size_xy)
            centre = reference.support_center_xy() - reference.center_xy
            half = np.full(2, room / math.sqrt(2))  # fits the support whatever its yaw
            return self._box(relation, reference, viewer, centre @ axes.T, half,
                             reference.support_z)  # fmt: skip
        if relation == "above":
            z = reference.top_z + ABOVE_M - active.extent.aabb_min[2]
            held = self._box(relation, reference, viewer, np.zeros(2), ref_half / 2, z)
            return replace(held, resting=False)
        underside = reference.pose.position[2] + reference.extent.clearance_z
        if underside - table_top_z < active.extent.height + 0.01:  # below / under
            raise NotExecutable(
                f"there is no room under {reference.object_id} for {active.object_id}"
            )
        return self._box(relation, reference, viewer, np.zeros(2), ref_half / 2, table_top_z)

    @staticmethod
    def _between(first: Placement, second: Placement, active: Placement) -> BoxField:
        """A thin box over the free stretch of the line joining the two references."""
        line = second.center_xy - first.center_xy
        length = float(np.linalg.norm(line))
        u = line / max(length, 1e-9)
        lo = first.reach_along(u) + active.reach_along(u) + GAP_M / 2
        hi = length - second.reach_along(u) - active.reach_along(u) - GAP_M / 2
        if hi <= lo:
            raise NotExecutable(
                f"there is no room for {active.object_id} between {first.object_id} and "
                f"{second.object_id}"
            )
        centre = first.center_xy + u * (lo + hi) / 2
        half = (max(MIN_HALF_M, (hi - lo) / 2), DEPTH_M / 4)
        perp = np.array([-u[1], u[0]])
        spread = np.outer(u, u) * half[0] ** 2 / 3 + np.outer(perp, perp) * half[1] ** 2 / 3
        return BoxField(
            relation="between",
            reference_id=first.object_id,
            mean_xy=(float(centre[0]), float(centre[1])),
            covariance_xy=(
                (float(spread[0, 0]), float(spread[0, 1])),
                (float(spread[1, 0]), float(spread[1, 1])),
            ),
            z_m=float(min(first.pose.position[2], second.pose.position[2])),
            reference_2_id=second.object_id,
            half_fl=half,
            yaw_rad=math.atan2(float(u[1]), float(u[0])),
        )

    @staticmethod
    def _box(
        relation: str, reference: Placement, viewer: Viewpoint, offset_fl: Array, half_fl: Array,
        z_m: float,
    ) -> BoxField:  # fmt: skip
        """A box centred `offset_fl` (viewer's forward, left) from the reference's centre."""
        fwd, left = viewer.forward, viewer.left
        centre = reference.center_xy + offset_fl[0] * fwd + offset_fl[1] * left
        hf, hl = (max(MIN_HALF_M, float(h)) for h in half_fl)
        spread = np.outer(fwd, fwd) * hf**2 / 3 + np.outer(left, left) * hl**2 / 3
        return BoxField(
            relation=relation,
            reference_id=reference.object_id,
            mean_xy=(float(centre[0]), float(centre[1])),
            covariance_xy=(
                (float(spread[0, 0]), float(spread[0, 1])),
                (float(spread[1, 0]), float(spread[1, 1])),
            ),
            z_m=float(z_m),
            half_fl=(hf, hl),
            yaw_rad=viewer.yaw_rad,
        )


@hookimpl
def nlmanip_register_components(registry: ComponentRegistry) -> None:
    registry.add_spatial_model("box", BoxSpatialModel)
