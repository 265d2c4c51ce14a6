"""Contacts on convex edges (`nlmanip_grasp_icr.edges`): where they are offered, and the
grasp they make possible, a screwdriver's hexagonal handle lying flat, picked from above."""

from __future__ import annotations

import contextlib

import numpy as np
import pytest
from nlmanip_grasp_icr.edges import NEIGHBOUR_M, with_edge_contacts

from nlmanip.errors import NoGraspFound
from nlmanip.geometry import Pose, sphere_directions
from nlmanip.objectdb.ply import LABEL_E, LABEL_F, LabelledCloud
from nlmanip.pipeline import Pipeline
from nlmanip.stages.grasp import SupportPlane


def _faces(step_m: float = 0.002) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """A 4 cm cube's six faces sampled on a grid: points and outward normals per face."""
    g = np.arange(-0.02 + step_m / 2, 0.02, step_m)
    u, v = (a.ravel() for a in np.meshgrid(g, g))
    points, normals = [], []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            p = np.zeros((len(u), 3))
            p[:, axis] = 0.02 * sign
            p[:, (axis + 1) % 3], p[:, (axis + 2) % 3] = u, v
            n = np.zeros_like(p)
            n[:, axis] = sign
            points.append(p)
            normals.append(n)
    return points, normals


def _cloud(
    points: list[np.ndarray], normals: list[np.ndarray], labels: np.ndarray
) -> LabelledCloud:
    return LabelledCloud(np.concatenate(points), np.concatenate(normals), labels.astype(np.uint8))


def test_a_cubes_edge_contacts_lie_on_its_edges_with_normals_between_its_faces() -> None:
    points, normals = _faces()
    cloud = _cloud(points, normals, np.full(sum(len(p) for p in points), LABEL_F))
    edged = with_edge_contacts(cloud)
    added = edged.cloud.points_object[len(cloud) :]
    turned = edged.cloud.normals_object[len(cloud) :]
    assert len(added) > 12 * 10  # along each of the 12 edges
    # near an edge: two coordinates near the faces' ±2 cm
    near_face = np.abs(np.abs(added) - 0.02) < NEIGHBOUR_M
    assert (near_face.sum(axis=1) >= 2).all()
    # unit normals with two components, both outward, none along a face's own normal
    assert np.allclose(np.linalg.norm(turned, axis=1), 1.0)
    assert ((np.abs(turned) > 0.2).sum(axis=1) == 2).all()
    assert (np.einsum("ij,ij->i", turned, np.sign(added)) > 0).all()
    # each stands for an original point beside it, whose label it takes
    gap = np.linalg.norm(added - cloud.points_object[edged.source[len(cloud) :]], axis=1)
    assert gap.max() <= NEIGHBOUR_M
    assert (edged.source[: len(cloud)] == np.arange(len(cloud))).all()


def test_no_edge_contacts_in_a_groove_or_across_a_label_border() -> None:
    points, normals = _faces()
    # two faces meeting at a concave corner: the cube's inside seen from within
    inside = _cloud(
        [points[0], points[2]], [-normals[0], -normals[2]], np.zeros(2 * len(points[0]))
    )
    assert len(with_edge_contacts(inside).cloud) == len(inside)
    # the same two faces from outside, one F and one E: the border stays where it was
    labels = np.concatenate([np.full(len(points[0]), LABEL_F), np.full(len(points[2]), LABEL_E)])
    border = _cloud([points[0], points[2]], [normals[0], normals[2]], labels)
    assert len(with_edge_contacts(border).cloud) == len(border)


def test_a_screwdriver_lying_on_a_flat_face_is_picked_from_above_by_its_side_edges() -> None:
    """Its lower faces sit below a fingertip's reach above the table and its upper ones push it
    down: only contacts on the edges between them hold it against a lift."""
    pipe = Pipeline()
    support = SupportPlane.under(Pose((0.6, -0.3, 0.0), (0.0, 0.0, 0.0, 1.0)), 0.0)
    found = []
    for d in sphere_directions(40):
        if d[2] > -0.7:  # from above only
            continue
        with pytest.raises(NoGraspFound):  # on its faces alone
            pipe.plan_grasp("screwdriver", "pick", approach_object=d[None], support=support)
        with contextlib.suppress(NoGraspFound):
            found.append(
                pipe.plan_grasp(
                    "screwdriver",
                    "pick",
                    approach_object=d[None],
                    support=support,
                    edge_contacts=True,
                )
            )
    assert found
    for g in found:
        assert g.epsilon > 0
        assert all(c.label == "F" for c in g.contacts)
        # some contact pushes level on a side edge (no face's normal is this level)
        assert any(
            abs(c.normal_object[1]) > 0.9 and abs(c.normal_object[2]) < 0.3 for c in g.contacts
        )
