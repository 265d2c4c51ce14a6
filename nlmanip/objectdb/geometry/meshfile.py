"""Mesh files: OBJ out (one group per part), OBJ / STL / PLY in (for `nlmanip objects add`)."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np

from nlmanip.errors import ObjectDBError
from nlmanip.objectdb.geometry.mesh import Mesh


def obj_text(groups: list[tuple[str, Mesh]]) -> str:
    """Wavefront OBJ with one `g` group per named mesh, vertices in metres (6 decimals)."""
    lines = ["# nlmanip object mesh, metres, object frame"]
    offset = 1
    for name, mesh in groups:
        lines.append(f"g {name}")
        lines += [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in mesh.vertices.tolist()]
        lines += [f"f {a + offset} {b + offset} {c + offset}" for a, b, c in mesh.faces.tolist()]
        offset += len(mesh.vertices)
    return "\n".join(lines) + "\n"


def read_mesh(path: Path) -> Mesh:
    """A triangle mesh from OBJ, STL (ASCII or binary) or PLY (ASCII or binary LE), as written."""
    suffix = path.suffix.lower()
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise ObjectDBError(f"cannot read mesh: {exc.strerror}", str(path)) from exc
    except ValueError as exc:  # a NUL in the path
        raise ObjectDBError(f"cannot read mesh: {exc}", str(path)) from exc
    readers = {".obj": _read_obj_bytes, ".stl": _read_stl, ".ply": _read_ply_mesh}
    if suffix not in readers:
        raise ObjectDBError("mesh must be .obj, .stl or .ply", str(path))
    try:
        mesh = readers[suffix](data, str(path))
    except (ValueError, IndexError, struct.error) as exc:
        # the readers check what they expect; a file broken in some other way (a short row,
        # a bad count) still fails as a malformed file, not as a crash
        raise ObjectDBError(f"malformed {suffix[1:].upper()} mesh: {exc}", str(path)) from exc
    if len(mesh.faces) == 0:
        raise ObjectDBError("the mesh has no triangles", str(path))
    if not np.isfinite(mesh.vertices).all():
        raise ObjectDBError("the mesh has non-finite vertices", str(path))
    if mesh.faces.min() < 0 or mesh.faces.max() >= len(mesh.vertices):
        raise ObjectDBError("a face refers to a vertex that does not exist", str(path))
    return mesh


def _read_obj_bytes(data: bytes, where: str) -> Mesh:
    return _read_obj(data.decode("utf-8", errors="replace"), where)


def _read_obj(text: str, where: str) -> Mesh:
    vertices, faces = [], []
    for number, line in enumerate(text.splitlines(), 1):
        parts = line.split()
        if not parts:
            continue
        try:
            if parts[0] == "v":
                if len(parts) < 4:
                    raise ValueError("a vertex needs x, y and z")
                vertices.append([float(x) for x in parts[1:4]])
            elif parts[0] == "f":
                idx = [int(p.split("/")[0]) for p in parts[1:]]
                idx = [i - 1 if i > 0 else len(vertices) + i for i in idx]
                faces += [[idx[0], idx[k], idx[k + 1]] for k in range(1, len(idx) - 1)]
        except (ValueError, IndexError) as exc:
            raise ObjectDBError(f"malformed line {number}: {line.strip()!r}", where) from exc
    return Mesh(np.array(vertices, float).reshape(-1, 3), np.array(faces, int).reshape(-1, 3))


def _read_stl(data: bytes, where: str) -> Mesh:
    if data[:5] == b"solid" and b"facet" in data[:1000]:
        coords = [
            [float(x) for x in line.split()[1:4]]
            for line in data.decode("ascii", errors="replace").splitlines()
            if line.strip().startswith("vertex")
        ]
        tri = np.array(coords, float).reshape(-1, 3, 3)
    else:
        if len(data) < 84:
            raise ObjectDBError("truncated binary STL", where)
        (count,) = struct.unpack_from("<I", data, 80)
        if len(data) < 84 + 50 * count:
            raise ObjectDBError(f"truncated binary STL ({count} triangles announced)", where)
        table = np.frombuffer(
            data[84 : 84 + 50 * count],
            dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")]),
        )
        tri = table["v"].astype(float)
    vertices = tri.reshape(-1, 3)
    return _weld(vertices, np.arange(len(vertices)).reshape(-1, 3))


def _read_ply_mesh(data: bytes, where: str) -> Mesh:
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise ObjectDBError("not a PLY file", where)
    header = data[:end].decode("ascii", errors="replace").splitlines()
    body = data[data.index(b"\n", end) + 1 :]
    fmt = next((h.split()[1] for h in header if h.startswith("format")), "")
    elements: list[tuple[str, int, list[list[str]]]] = []
    for h in header:
        p = h.split()
        if p and p[0] == "element":
            elements.append((p[1], int(p[2]), []))
        elif p and p[0] == "property" and elements:
            elements[-1][2].append(p[1:])
    names = [e[0] for e in elements]
    if "vertex" not in names or "face" not in names:
        raise ObjectDBError("a mesh PLY needs vertex and face elements", where)
    if fmt != "ascii":
        raise ObjectDBError("binary PLY meshes are not supported; use OBJ, STL or ASCII PLY", where)
    rows = body.decode("ascii", errors="replace").splitlines()
    vertices, faces, cursor = [], [], 0
    for name, count, _props in elements:
        for row in rows[cursor : cursor + count]:
            values = row.split()
            if name == "vertex":
                vertices.append([float(v) for v in values[:3]])
            elif name == "face":
                n = int(values[0])
                idx = [int(v) for v in values[1 : 1 + n]]
                faces += [[idx[0], idx[k], idx[k + 1]] for k in range(1, n - 1)]
        cursor += count
    return Mesh(np.array(vertices, float).reshape(-1, 3), np.array(faces, int).reshape(-1, 3))


def _weld(vertices: np.ndarray, faces: np.ndarray) -> Mesh:
    """Merge coincident vertices (STL stores each triangle's corners separately)."""
    rounded = np.round(vertices / 1e-9).astype(np.int64)
    _, inverse = np.unique(rounded, axis=0, return_inverse=True)
    first = np.zeros(inverse.max() + 1, int)
    first[inverse[::-1]] = np.arange(len(inverse))[::-1]
    return Mesh(vertices[first], inverse.reshape(-1)[faces])
