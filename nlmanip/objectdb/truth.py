"""Measuring labels and segments against the construction ground truth of `parts.yaml`.

The truth is which part each mesh face came from and that part's area label; a cloud point
belongs to the part whose surface it lies on. Scores: per-label IoU, agreement (share of points
whose label equals the truth) and over-/under-segmentation of LCCP segments against parts.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from numpy.typing import NDArray

from nlmanip.errors import ObjectDBError
from nlmanip.objectdb.geometry.mesh import Mesh
from nlmanip.objectdb.geometry.meshfile import read_mesh

LABEL_OF = {"F": 0, "A": 1, "E": 2}


@dataclass(frozen=True)
class Truth:
    """Per cloud point: `part` (index into `part_names`) and that part's `label` (0 F, 1 A, 2 E)."""

    part_names: tuple[str, ...]
    part: NDArray[np.int64]
    label: NDArray[np.uint8]


def point_truth(folder: Path, points: NDArray[np.float64]) -> Truth:
    """The ground truth of each point of `points` (object frame), from mesh.obj and parts.yaml."""
    from scipy.spatial import cKDTree

    parts_file = folder / "parts.yaml"
    try:
        rows = yaml.safe_load(parts_file.read_text(encoding="utf-8"))["parts"]
    except (OSError, KeyError, TypeError, yaml.YAMLError) as exc:
        raise ObjectDBError(f"no readable ground truth: {exc}", str(parts_file)) from exc
    mesh = read_mesh(folder / "mesh.obj")
    dense, owner = [], []
    rng = np.random.default_rng(0)
    for index, row in enumerate(rows):
        first, last = row["faces"]
        part = Mesh(mesh.vertices, mesh.faces[first:last])
        areas = part.triangle_areas()
        n = max(200, int(areas.sum() / 1e-6))  # about one sample per square millimetre
        faces = rng.choice(len(areas), size=n, p=areas / areas.sum())
        u, v = rng.random(n), rng.random(n)
        flip = u + v > 1
        u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
        a, b, c = (part.vertices[part.faces[faces, i]] for i in range(3))
        dense.append(a + u[:, None] * (b - a) + v[:, None] * (c - a))
        owner.append(np.full(n, index))
    _, nearest = cKDTree(np.concatenate(dense)).query(points)
    part_of_point = np.concatenate(owner)[nearest]
    label_of_part = np.array([LABEL_OF[row["truth"]] for row in rows], np.uint8)
    return Truth(tuple(r["name"] for r in rows), part_of_point, label_of_part[part_of_point])


def label_scores(predicted: NDArray[np.uint8], truth: Truth) -> dict[str, Any]:
    """IoU per label present in the truth or the prediction, and overall agreement."""
    out: dict[str, Any] = {"agreement": float(np.mean(predicted == truth.label))}
    for name, value in LABEL_OF.items():
        p, t = predicted == value, truth.label == value
        union = int((p | t).sum())
        if union:
            out[f"iou_{name}"] = float((p & t).sum() / union)
    return out


def segmentation_scores(segment: NDArray[np.int64], truth: Truth) -> dict[str, Any]:
    """Over-segmentation: parts split across several segments; under-: segments spanning parts.

    A segment "covers" a part when it holds ≥ 10 % of the part's points; a part is split when
    two or more segments cover it, a segment is merged when it covers two or more parts.
    """
    n_parts = len(truth.part_names)
    n_seg = int(segment.max()) + 1
    table = np.zeros((n_seg, n_parts), int)
    np.add.at(table, (segment, truth.part), 1)
    part_sizes = table.sum(axis=0)
    covers = table >= 0.1 * np.maximum(part_sizes, 1)
    return {
        "segments": n_seg,
        "parts": n_parts,
        "over_segmented_parts": int((covers.sum(axis=0) > 1).sum()),
        "under_segmented_segments": int((covers.sum(axis=1) > 1).sum()),
        "best_part_iou": {
            truth.part_names[j]: round(
                float(
                    max(
                        table[i, j] / (part_sizes[j] + table[i].sum() - table[i, j])
                        for i in range(n_seg)
                    )
                ),
                3,
            )
            for j in range(n_parts)
        },
    }


def quality_table(pipe: Any) -> list[dict[str, Any]]:
    """Per built-in object: raw clusterer proposal and shipped labels, scored against truth.

    Objects without ground truth (imported by users) are skipped.
    """
    from nlmanip.objectdb.ply import read_ply

    rows = []
    for entry in pipe.catalog:
        if not (entry.folder / "parts.yaml").is_file():
            continue
        cloud = read_ply(entry.require_cloud())
        truth = point_truth(entry.folder, cloud.points_object)
        proposal = pipe.clusterer.segment(cloud, entry.kind)
        raw = label_scores(proposal.labels_per_point(), truth)
        shipped = label_scores(cloud.labels, truth)
        rows.append(
            {
                "object": entry.name,
                "kind": entry.kind,
                "points": len(cloud),
                "time_s": proposal.time_s,
                "raw": raw,
                "segmentation": segmentation_scores(proposal.segment_of_point, truth),
                "shipped_agreement": shipped["agreement"],
                "validated": bool(entry.labels and entry.labels.validated),
            }
        )
    return rows
