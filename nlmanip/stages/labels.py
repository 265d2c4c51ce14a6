"""Stage `labels`: an object's cloud split into segments, each proposed as A, E or F (§4.1).

A `Clusterer` proposes; a person reviews once per object (`nlmanip.objectdb.validation`).
Labels: A — action area the hand must touch (trigger, button); E — environment area that must
stay free (nozzle, blade, rim); F — free area, anything else.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from nlmanip.objectdb.ply import LABEL_A, LABEL_E, LABEL_F, LabelledCloud

AREA_LABELS = ("A", "E", "F")
LABEL_VALUES = {"F": LABEL_F, "A": LABEL_A, "E": LABEL_E}


@dataclass(frozen=True)
class Segment:
    """One segment: `size` points, `centroid_object` [m] in the object frame, its labels.

    `proposed` is what the clusterer suggested; `label` is the current one (after review).
    """

    id: int
    size: int
    centroid_object: tuple[float, float, float]
    proposed: str
    label: str

    def __post_init__(self) -> None:
        if self.proposed not in AREA_LABELS or self.label not in AREA_LABELS:
            raise ValueError(f"segment labels must be one of {AREA_LABELS}")

    def to_json(self) -> dict[str, Any]:
        return {
            "id": self.id,
            "points": self.size,
            "centroid": [round(c, 5) for c in self.centroid_object],
            "proposed": self.proposed,
            "label": self.label,
        }


@dataclass(frozen=True)
class Segmentation:
    """A clusterer's output for one cloud: `segment_of_point` (N,) ids into `segments`."""

    segment_of_point: NDArray[np.int64]
    segments: tuple[Segment, ...]
    clusterer: str
    time_s: float
    details: dict[str, Any] = field(default_factory=dict)

    def labels_per_point(self) -> NDArray[np.uint8]:
        """cloud.ply label values (0 F, 1 A, 2 E) from each segment's current label."""
        table = np.zeros(max(s.id for s in self.segments) + 1, np.uint8)
        for s in self.segments:
            table[s.id] = LABEL_VALUES[s.label]
        return table[self.segment_of_point]


@dataclass(frozen=True)
class ClustererContext:
    """What a clusterer is built with: a cache folder for anything it wants to keep."""

    cache_dir: Path


class Clusterer(ABC):
    """A labels-stage component: `segment(cloud, kind)` → `Segmentation` with proposals.

    `kind` is the object's kind (`device`, `tool`, `container`, `support`, `passive`), which
    guides which segments are proposed as A and E. Deterministic for a given cloud.
    """

    def __init__(self, context: ClustererContext) -> None:
        self.context = context

    @abstractmethod
    def segment(self, cloud: LabelledCloud, kind: str) -> Segmentation:
        """Split `cloud` into segments and propose an area label for each."""
