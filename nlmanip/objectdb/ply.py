"""Labelled point clouds as PLY: vertex `x y z nx ny nz` (float) and `label` (uchar).

Reads ASCII and binary little-endian files with numpy (no per-point Python loop), writes binary
little-endian atomically. Label values: 0 = F (free), 1 = A (action), 2 = E (environment).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from nlmanip.atomic import write_atomic
from nlmanip.errors import ObjectDBError

_TYPES = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1",
    "short": "i2", "int16": "i2", "ushort": "u2", "uint16": "u2",
    "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8",
}  # fmt: skip
_REQUIRED = ("x", "y", "z", "nx", "ny", "nz")
LABEL_F, LABEL_A, LABEL_E = 0, 1, 2


@dataclass(frozen=True)
class LabelledCloud:
    """A point cloud in its object's frame.

    `points_object`: (N, 3) [m]; `normals_object`: (N, 3) outward unit normals;
    `labels`: (N,) uint8, 0 = F, 1 = A, 2 = E.
    """

    points_object: NDArray[np.float64]
    normals_object: NDArray[np.float64]
    labels: NDArray[np.uint8]

    def __len__(self) -> int:
        return int(self.points_object.shape[0])


def read_ply(
    path: Path, require_labels: bool = True, require_normals: bool = True
) -> LabelledCloud:
    """A labelled cloud; `require_*=False` accepts a bare scan (missing fields become zeros)."""
    where = str(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise ObjectDBError(f"cannot read: {exc.strerror}", where) from exc
    except ValueError as exc:  # a NUL in the path
        raise ObjectDBError(f"cannot read: {exc}", where) from exc
    end = raw.find(b"end_header")
    if not raw.startswith(b"ply") or end < 0:
        raise ObjectDBError("not a PLY file (no 'ply' magic or no end_header)", where, "header")
    header = raw[:end].decode("ascii", errors="replace").splitlines()
    newline = raw.find(b"\n", end)
    body = b"" if newline < 0 else raw[newline + 1 :]
    fmt, count, props = _header(header, where)
    names = [n for n, _ in props]
    wanted = ("x", "y", "z") + _REQUIRED[3:] * require_normals + ("label",) * require_labels
    for field in wanted:
        if field not in names:
            raise ObjectDBError(f"vertex property {field!r} is missing", where, field)
    if len(set(names)) != len(names):
        raise ObjectDBError("a vertex property is declared twice", where, "property")
    dtype = np.dtype([(n, "<" + t) for n, t in props])
    if fmt == "binary_little_endian":
        if len(body) < count * dtype.itemsize:
            raise ObjectDBError(f"truncated: {count} vertices announced", where, "vertex")
        table = np.frombuffer(body, dtype=dtype, count=count)
    else:
        rows = body.decode("ascii", errors="replace").split("\n")[:count]
        try:
            values = np.array([r.split() for r in rows], dtype=np.float64)
        except ValueError as exc:
            raise ObjectDBError(f"malformed vertex row: {exc}", where, "vertex") from exc
        if values.shape != (count, len(props)):
            raise ObjectDBError(f"expected {count} rows of {len(props)} values", where, "vertex")
        table = np.zeros(count, dtype=dtype)
        for i, n in enumerate(names):
            table[n] = values[:, i]
    points = np.stack([table[a] for a in "xyz"], axis=1).astype(np.float64)
    if "nx" in names:
        normals = np.stack([table[a] for a in ("nx", "ny", "nz")], axis=1).astype(np.float64)
    else:
        normals = np.zeros_like(points)
    if not np.isfinite(points).all() or not np.isfinite(normals).all():
        raise ObjectDBError("non-finite coordinates or normals", where, "vertex")
    labels = np.zeros(count, np.uint8)
    if "label" in names:
        # checked before the cast: a float label of NaN or 2.5 must not become a valid uchar
        raw_labels = table["label"].astype(np.float64)
        if not np.isin(raw_labels, (LABEL_F, LABEL_A, LABEL_E)).all():
            raise ObjectDBError("labels must be 0 (F), 1 (A) or 2 (E)", where, "label")
        labels = raw_labels.astype(np.uint8)
    return LabelledCloud(points, normals, labels)


def _header(lines: list[str], where: str) -> tuple[str, int, list[tuple[str, str]]]:
    fmt, count, props, in_vertex = "", None, [], False
    for line in lines[1:]:
        parts = line.split()
        if not parts or parts[0] in ("comment", "obj_info"):
            continue
        if parts[0] == "format":
            fmt = parts[1] if len(parts) > 1 else ""
        elif parts[0] == "element":
            in_vertex = parts[1:2] == ["vertex"]
            if count is None and not in_vertex:
                # the body is read as vertices from its first byte
                raise ObjectDBError("the vertex element must come first", where, "element vertex")
            if in_vertex:
                count = _count(parts, where)
        elif parts[0] == "property" and in_vertex:
            if len(parts) != 3 or parts[1] not in _TYPES:
                raise ObjectDBError(f"unsupported vertex property {line!r}", where, "property")
            props.append((parts[2], _TYPES[parts[1]]))
    if fmt not in ("ascii", "binary_little_endian"):
        raise ObjectDBError(
            f"format {fmt!r} unsupported (ascii, binary_little_endian)", where, "format"
        )
    if count is None:
        raise ObjectDBError("no vertex element", where, "element vertex")
    return fmt, count, props


def _count(parts: list[str], where: str) -> int:
    try:
        count = int(parts[2])
    except (IndexError, ValueError):
        count = -1
    if count < 1:
        raise ObjectDBError(
            f"{' '.join(parts)!r}: a cloud needs a positive vertex count", where, "element vertex"
        )
    return count


def write_ply(path: Path, cloud: LabelledCloud) -> None:
    """Write `cloud` as binary little-endian PLY, atomically."""
    n = len(cloud)
    dtype = np.dtype([(a, "<f4") for a in (*"xyz", "nx", "ny", "nz")] + [("label", "u1")])
    table = np.zeros(n, dtype=dtype)
    for i, a in enumerate("xyz"):
        table[a] = cloud.points_object[:, i]
        table["n" + a] = cloud.normals_object[:, i]
    table["label"] = cloud.labels
    header = (
        "ply\nformat binary_little_endian 1.0\ncomment nlmanip labelled cloud: 0=F 1=A 2=E\n"
        f"element vertex {n}\n"
        + "".join(f"property float {a}\n" for a in (*"xyz", "nx", "ny", "nz"))
        + "property uchar label\nend_header\n"
    )
    write_atomic(path, header.encode("ascii") + table.tobytes())


def label_counts(path: Path) -> dict[str, int]:
    labels = read_ply(path).labels
    counts = np.bincount(labels, minlength=3)
    return {"F": int(counts[LABEL_F]), "A": int(counts[LABEL_A]), "E": int(counts[LABEL_E])}
