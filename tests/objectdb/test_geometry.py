"""Mesh primitives, sampling and mass properties: small analytic cases (in trimesh's spirit)."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import cKDTree

from nlmanip.errors import ObjectDBError
from nlmanip.objectdb.extents import ObjectExtent, extent_of_cloud
from nlmanip.objectdb.geometry.mass import mass_properties
from nlmanip.objectdb.geometry.mesh import Mesh, box, cylinder, dish, ellipsoid, frustum, tube
from nlmanip.objectdb.geometry.meshfile import obj_text, read_mesh
from nlmanip.objectdb.geometry.sampling import inside, sample_surface

PRIMITIVES = {
    "box": (box((0.1, 0.2, 0.3)), 0.006),
    "cylinder_x": (cylinder(0.05, 0.2, "x", segments=96), np.pi * 0.05**2 * 0.2),
    "cylinder_-y": (cylinder(0.05, 0.2, "-y", segments=96), np.pi * 0.05**2 * 0.2),
    "frustum": (
        frustum(0.05, 0.02, 0.1, segments=96),
        np.pi * 0.1 / 3 * (0.05**2 + 0.001 + 0.02**2),
    ),
    "tube": (tube(0.04, 0.035, 0.1, segments=96), np.pi * (0.04**2 - 0.035**2) * 0.1),
    "ellipsoid": (ellipsoid((0.03, 0.02, 0.01), stacks=32, slices=64), 4 / 3 * np.pi * 6e-6),
}


@pytest.mark.parametrize("name", PRIMITIVES)
def test_primitives_are_watertight_outward_and_of_the_right_volume(name: str) -> None:
    mesh, expected = PRIMITIVES[name]
    assert mesh.is_watertight()
    assert mesh.volume() == pytest.approx(expected, rel=0.01)
    assert sum(p.volume() for p in mesh.convex_pieces()) == pytest.approx(expected, rel=0.01)


def test_dish_is_a_closed_shell_lighter_than_its_hull() -> None:
    d = dish((0.03, 0.02, 0.01), 0.0015)
    assert d.is_watertight() and 0 < d.volume() < d.convex_pieces()[0].volume()


def test_mass_properties_of_a_box_are_analytic() -> None:
    m = mass_properties([box((0.1, 0.2, 0.3), (1, 2, 3))], 2.0)
    assert np.allclose(m.com_object, [1, 2, 3])
    expected = 2.0 / 12 * np.array([0.2**2 + 0.3**2, 0.1**2 + 0.3**2, 0.1**2 + 0.2**2])
    assert np.allclose(np.diag(m.inertia_com), expected)
    assert np.allclose(m.inertia_com, np.diag(np.diag(m.inertia_com)))


def test_samples_are_even_on_the_outer_surface_with_outward_normals() -> None:
    parts = [box((0.1, 0.1, 0.1)), cylinder(0.02, 0.1, "x", (0.07, 0, 0))]
    s = sample_surface(parts, 3000, seed=1)
    assert len(s.points) == 3000
    d, _ = cKDTree(s.points).query(s.points, 2)
    assert d[:, 1].min() > 0.4 * np.median(d[:, 1])  # no clumps: Poisson-disk-like
    for piece in parts[0].convex_pieces() + parts[1].convex_pieces():
        assert not inside(s.points, piece, margin=1e-3).any()  # nothing buried in a part
    centre_dir = s.points - s.points.mean(axis=0)
    assert (np.einsum("ij,ij->i", centre_dir, s.normals) > -0.01).mean() > 0.95
    again = sample_surface(parts, 3000, seed=1)
    assert np.array_equal(again.points, s.points)


def test_obj_round_trip_and_stl_import(tmp_path: Path) -> None:
    mesh = box((0.1, 0.2, 0.3))
    (tmp_path / "m.obj").write_text(obj_text([("m", mesh)]))
    back = read_mesh(tmp_path / "m.obj")
    assert np.allclose(back.vertices, mesh.vertices) and np.array_equal(back.faces, mesh.faces)
    tri = mesh.vertices[mesh.faces].astype("<f4")
    body = b"".join(struct.pack("<3f", 0, 0, 0) + t.tobytes() + b"\0\0" for t in tri)
    (tmp_path / "m.stl").write_bytes(b"\0" * 80 + struct.pack("<I", len(tri)) + body)
    stl = read_mesh(tmp_path / "m.stl")
    assert len(stl.vertices) == 8 and stl.volume() == pytest.approx(0.006, rel=1e-4)


@pytest.mark.parametrize(
    ("name", "content"),
    [
        ("bad.obj", "v 0 0\nf 1 2 3\n"),
        ("empty.obj", "# nothing\n"),
        ("x.stl", "solid x\n"),
        ("m.fbx", ""),
    ],
)
def test_bad_meshes_are_typed_errors(tmp_path: Path, name: str, content: str) -> None:
    (tmp_path / name).write_text(content)
    with pytest.raises(ObjectDBError):
        read_mesh(tmp_path / name)


def _extent_of_parts(parts: list[Mesh]) -> ObjectExtent:
    s = sample_surface(parts, 6000)
    return extent_of_cloud(s.points, s.normals)


def test_room_under_a_stool_is_bounded_by_its_legs_and_a_box_has_none() -> None:
    legs = [box((0.03, 0.03, 0.28), (x, y, 0.14)) for x in (-0.185, 0.185) for y in (-0.185, 0.185)]
    stool = _extent_of_parts([box((0.4, 0.4, 0.02), (0, 0, 0.29)), *legs])
    assert stool.underside_z == pytest.approx(0.28, abs=0.005)
    lo, hi = stool.under_span_min_xy, stool.under_span_max_xy
    assert lo is not None and hi is not None
    # a leg-free box from the middle: it stops at the legs' inner faces on one axis at least
    assert min(hi[0] - lo[0], hi[1] - lo[1]) <= 0.34 + 0.01
    assert lo[0] < -0.15 and hi[1] > 0.15
    solid = _extent_of_parts([box((0.2, 0.2, 0.1), (0, 0, 0.05))])
    assert solid.underside_z is None and solid.clearance_z == pytest.approx(0.0, abs=1e-3)
