"""`nlmanip objects add MESH`: a user's OBJ/STL/PLY mesh (or PLY scan) into the database.

The mesh is scaled to metres and moved to the database's frame convention (footprint centred on
the origin, resting on z = 0), its faces turned outward, its cloud sampled and clustered, and the
object left unvalidated for a person to review. Re-importing an unchanged mesh keeps validated
labels; a changed one comes back unvalidated (the builder's rule).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from nlmanip.errors import ObjectDBError
from nlmanip.objectdb.build import BuildReport, build_object, thin_scan
from nlmanip.objectdb.catalog import RESERVED_FOLDERS
from nlmanip.objectdb.designs import Design, Part
from nlmanip.objectdb.geometry.mesh import Mesh, convex_hull
from nlmanip.objectdb.geometry.meshfile import read_mesh
from nlmanip.objectdb.scan import estimate_normals, is_scan, read_scan
from nlmanip.stages.parse import OBJECT_KINDS

if TYPE_CHECKING:
    from nlmanip.pipeline import Pipeline

_NAME = re.compile(r"^[a-z][a-z0-9]*(?:_[a-z0-9]+)*$")
#: Density used for the mass when none is given [kg/m³] (plastic, wood).
DEFAULT_DENSITY = 600.0
#: A mesh larger than this is assumed to be in millimetres unless a scale is given [m].
_LARGEST_PLAUSIBLE_M = 3.0


def import_mesh(
    pipe: Pipeline,
    mesh_path: Path,
    name: str,
    kind: str,
    synonyms: tuple[str, ...] = (),
    verbs: tuple[str, ...] = (),
    scale: float | None = None,
    mass_kg: float | None = None,
    keep_frame: bool = False,
) -> BuildReport:
    if not _NAME.match(name) or name in RESERVED_FOLDERS:
        raise ObjectDBError(
            "object names are lowercase words joined by underscores (e.g. coffee_mug)", name, "name"
        )
    if kind not in OBJECT_KINDS:
        raise ObjectDBError(f"kind must be one of {', '.join(OBJECT_KINDS)}", name, "kind")
    scan = is_scan(mesh_path) if mesh_path.is_file() else False
    if scan:
        points = read_scan(mesh_path)
        mesh = Mesh(points, np.zeros((0, 3), np.int64))
    else:
        mesh = read_mesh(mesh_path)
    extent = float((mesh.vertices.max(axis=0) - mesh.vertices.min(axis=0)).max())
    if scale is None:
        scale = 0.001 if extent > _LARGEST_PLAUSIBLE_M else 1.0
    if scale <= 0:
        raise ObjectDBError("scale must be positive", str(mesh_path), "scale")
    vertices = mesh.vertices * scale
    if not keep_frame:
        lo, hi = vertices.min(axis=0), vertices.max(axis=0)
        vertices = vertices - np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, lo[2]])
    size = float((vertices.max(axis=0) - vertices.min(axis=0)).max())
    if not 0.005 <= size <= _LARGEST_PLAUSIBLE_M:
        raise ObjectDBError(
            f"the mesh is {size:.4f} m across after scaling by {scale}; pass --scale so that it "
            "measures between 5 mm and 3 m",
            str(mesh_path),
            "scale",
        )
    hull = convex_hull(vertices)
    if scan:  # no faces: the hull is the solid (see nlmanip.objectdb.scan)
        solid = hull
    else:
        faces = mesh.faces
        if Mesh(vertices, faces).volume() < 0:  # inside-out: turn the faces outward
            faces = faces[:, ::-1].copy()
        # The simulator collides a moving mesh as its convex hull; say so with that piece.
        solid = Mesh(vertices, faces, (hull,))
    volume = abs(hull.volume())
    design = Design(
        name=name,
        kind=kind,
        synonyms=tuple(s.strip().lower() for s in synonyms if s.strip()),
        verbs=tuple(v.strip().lower() for v in verbs if v.strip()),
        mass_kg=mass_kg if mass_kg is not None else round(max(0.01, DEFAULT_DENSITY * volume), 3),
        parts=(Part("mesh", "F", solid),),
    )
    folder = pipe.settings.paths.objectdb / name
    samples = thin_scan(vertices, estimate_normals(vertices)) if scan else None
    report = build_object(design, folder, write_truth=False, scan=samples)
    pipe.forget_catalog()
    if report.geometry_changed:
        from nlmanip.objectdb.validation import propose

        propose(pipe, name, force=True)
    return report
