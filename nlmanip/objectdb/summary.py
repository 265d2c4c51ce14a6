"""One line of `nlmanip objects --json` per object: kind, validation and label counts."""

from __future__ import annotations

from typing import Any

from nlmanip.objectdb.catalog import ObjectEntry

LABEL_NAMES = ("F", "A", "E")  # cloud.ply `label` values 0, 1, 2


def summarise(entry: ObjectEntry) -> dict[str, Any]:
    """`{"name", "kind", "validated", "points", "labels": {"A", "E", "F"}}` (CONTRACT.md).

    An object without geometry has 0 points and all label counts 0.
    """
    counts = dict.fromkeys(("A", "E", "F"), 0)
    points = 0
    if entry.cloud_path is not None and entry.cloud_path.is_file():
        from nlmanip.objectdb.ply import label_counts

        found = label_counts(entry.cloud_path)
        points = sum(found.values())
        counts.update(found)
    return {
        "name": entry.name,
        "kind": entry.kind,
        "validated": bool(entry.labels and entry.labels.validated),
        "points": points,
        "labels": counts,
    }
