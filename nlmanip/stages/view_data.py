"""What the views draw of the spatial and grasp stages: a field as weighted points, a grasp's
areas as points per finger. Plain numpy, so any viewer can draw them.
"""

from __future__ import annotations

import numpy as np

from nlmanip.objectdb.ply import LabelledCloud
from nlmanip.scene import Table
from nlmanip.stages.grasp import Grasp
from nlmanip.stages.spatial import SemanticField
from nlmanip.stages.view import FieldPoints, FingerRegions

#: Grid cells across a field's drawn extent; 48² points stay light over the ZMQ socket.
FIELD_GRID = 48
#: Points weighing less than this are not drawn: they are the field's empty tail.
FIELD_MIN_WEIGHT = 0.02
#: A Gaussian field is drawn out to this many standard deviations.
FIELD_SIGMAS = 3.0
#: Around the chosen contact, the graspable points this close stand for the ICR when the
#: planner does not report it (the ICR planner grows its regions to this radius).
ICR_RADIUS_M = 0.03


def field_points(field: SemanticField, table: Table | None = None) -> FieldPoints:
    """`field` sampled on a grid in its plane; a resting field only over the table, where
    goals can be."""
    mean = np.asarray(field.mean_xy, float)
    if field.radius_m > 0:
        half = field.radius_m + FIELD_SIGMAS * field.radial_sigma_m
    else:
        half = FIELD_SIGMAS * float(
            np.sqrt(np.linalg.eigvalsh(np.asarray(field.covariance_xy))[-1])
        )
    axis = np.linspace(-half, half, FIELD_GRID)
    gx, gy = np.meshgrid(mean[0] + axis, mean[1] + axis)
    xy = np.column_stack([gx.ravel(), gy.ravel()])
    if table is not None and field.resting:
        inside = np.array([table.contains_xy(float(x), float(y)) for x, y in xy], bool)
        xy = xy[inside] if inside.any() else xy
    weights = field.weight(xy)
    keep = weights >= FIELD_MIN_WEIGHT
    points = np.column_stack([xy[keep], np.full(int(keep.sum()), field.z_m)])
    return FieldPoints(field.relation, field.reference_id, points, weights[keep])


def finger_regions(grasp: Grasp, cloud: LabelledCloud) -> tuple[FingerRegions, ...]:
    """Per finger of `grasp` that has areas: its graspable points and its ICR, object frame;
    () for a grasp planned without areas."""
    if grasp.areas is None:
        return ()
    points = cloud.points_object
    contacts = {c.finger: np.asarray(c.position_object, float) for c in grasp.contacts}
    out = []
    for finger, indices in grasp.areas.graspable.items():
        graspable = points[np.asarray(indices, np.int64)]
        if finger in grasp.areas.contact_regions:
            icr = points[np.asarray(grasp.areas.contact_regions[finger], np.int64)]
        elif finger in contacts and len(graspable):
            near = np.linalg.norm(graspable - contacts[finger], axis=1) <= ICR_RADIUS_M
            icr = graspable[near]
        else:
            icr = np.zeros((0, 3))
        out.append(FingerRegions(finger, graspable, icr))
    return tuple(out)
