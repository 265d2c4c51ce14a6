"""Fuzzing the cloud (`cloud.ply`) and mesh (OBJ / STL / PLY) readers: a file either loads as
what it claims to be or is refused with an `ObjectDBError` naming the file and, when the
header parsed, the field at fault."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
from budget import budget
from hypothesis import example, given
from hypothesis import strategies as st

from nlmanip.errors import ObjectDBError
from nlmanip.objectdb.geometry.meshfile import read_mesh
from nlmanip.objectdb.ply import LabelledCloud, read_ply, write_ply

_SCRATCH = Path(tempfile.mkdtemp(prefix="nlmanip-fuzz-ply-"))
TYPES = ["float", "double", "uchar", "int", "short", "char", "uint", "list", "float16", ""]
NAMES = ["x", "y", "z", "nx", "ny", "nz", "label", "red", "x", ""]


def _valid_cloud(n: int = 5) -> bytes:
    rng = np.random.default_rng(n)
    normals = rng.normal(size=(n, 3))
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    path = _SCRATCH / "valid.ply"
    write_ply(path, LabelledCloud(rng.normal(size=(n, 3)) * 0.05, normals, np.zeros(n, np.uint8)))
    return path.read_bytes()


VALID = _valid_cloud()


@st.composite
def headers(draw: st.DrawFn) -> bytes:
    """A PLY header with plausible but shuffled, missing or misspelt lines, then a body."""
    fmt = draw(st.sampled_from(["ascii", "binary_little_endian", "binary_big_endian", "", "utf8"]))
    count = draw(st.one_of(st.integers(-3, 12), st.sampled_from(["", "x", "1e3", "99999999999"])))
    props = draw(
        st.lists(
            st.tuples(st.sampled_from(TYPES), st.sampled_from(NAMES)).map(
                lambda tn: f"property {tn[0]} {tn[1]}".rstrip()
            ),
            max_size=9,
        )
    )
    lines = ["ply", f"format {fmt} 1.0".replace("  ", " "), f"element vertex {count}", *props]
    if draw(st.booleans()):
        lines.insert(draw(st.integers(1, len(lines))), draw(st.sampled_from(
            ["comment hi", "element face 2", "property list uchar int vertex_indices", "format",
             "element", "element vertex", "property", "obj_info x"]
        )))  # fmt: skip
    end = draw(st.sampled_from(["end_header\n", "end_header", "end_header\r\n", ""]))
    body = draw(
        st.one_of(
            st.binary(max_size=300),
            st.lists(
                st.lists(st.sampled_from(["0", "1", "-1", "0.5", "nan", "inf", "1e999", "x", "3"]),
                         max_size=8).map(" ".join),
                max_size=14,
            ).map(lambda rows: "\n".join(rows).encode()),
        )
    )  # fmt: skip
    return ("\n".join(lines) + "\n" + end).encode() + body


def _check_cloud(data: bytes) -> None:
    path = _SCRATCH / "cloud.ply"
    path.write_bytes(data)
    try:
        cloud = read_ply(path)
    except ObjectDBError as exc:
        assert exc.file == str(path) and str(path) in exc.message
        assert exc.field, f"no field named in {exc.message!r}"
        return
    assert len(cloud) > 0
    assert cloud.points_object.shape == cloud.normals_object.shape == (len(cloud), 3)
    assert np.isfinite(cloud.points_object).all() and cloud.labels.max() <= 2


@budget(250)
@given(headers())
@example(VALID)
@example(VALID.replace(b"element vertex 5", b"element vertex 0"))
@example(VALID[: VALID.index(b"end_header") + 10])
@example(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\nend_header")
def test_cloud_headers_load_or_are_refused_naming_file_and_field(data: bytes) -> None:
    _check_cloud(data)


@budget(150)
@given(st.binary(max_size=400), st.integers(0, len(VALID)))
def test_corrupted_clouds_load_or_are_refused(noise: bytes, at: int) -> None:
    _check_cloud(VALID[:at] + noise + VALID[at + len(noise) :])


MESHES = {
    ".obj": b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    ".stl": b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
    b"vertex 0 1 0\nendloop\nendfacet\nendsolid t\n",
    ".ply": b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    b"property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
    b"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
}


@budget(200)
@given(
    st.sampled_from(sorted(MESHES)),
    st.one_of(st.binary(max_size=300), st.text(max_size=200).map(str.encode)),
    st.integers(0, 120),
)
def test_mesh_files_load_or_are_refused_naming_the_file(suffix: str, noise: bytes, at: int) -> None:
    path = _SCRATCH / f"mesh{suffix}"
    good = MESHES[suffix]
    path.write_bytes(good[:at] + noise + good[at + len(noise) :])
    try:
        mesh = read_mesh(path)
    except ObjectDBError as exc:
        assert exc.file == str(path) and str(path) in exc.message
        return
    assert len(mesh.faces) > 0 and np.isfinite(mesh.vertices).all()
