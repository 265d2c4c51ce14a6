"""From LCCP segments to proposed A / E / F labels, by the object's kind and geometric priors.

Priors rely on the object-frame convention of the database (+z up, +x towards the functional
end; `nlmanip/objectdb/designs`). They only propose: a person reviews every object once.

* device: A is a small segment protruding below the working axis near the front (a trigger);
  E are the segments beyond the front of the main body (nozzle, chuck, bit).
* tool: the handle is the segment holding the rearmost point; E are the segments wholly in
  front of the handle (blade, bowl of a spoon, shaft).
* container: E is the rim, a band at the top, split off the segment(s) that reach it.
* support, passive: everything is F.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: A trigger is small: under this share of the cloud's points.
TRIGGER_MAX_SHARE = 0.08
#: Height of a container's rim band [m].
RIM_BAND_M = 0.012
#: A working end must start this far in front of the body [m].
FRONT_MARGIN_M = 0.008


def split_rim(points: Array, segment: IntArray) -> IntArray:
    """A container's top band becomes a segment of its own (LCCP keeps a smooth wall whole)."""
    top = points[:, 2].max()
    band = points[:, 2] > top - RIM_BAND_M
    out = segment.copy()
    out[band] = segment.max() + 1
    return out


def propose(points: Array, segment: IntArray, kind: str) -> dict[int, str]:
    """Proposed label per segment id."""
    ids = np.unique(segment)
    labels = dict.fromkeys((int(i) for i in ids), "F")
    if kind in ("support", "passive") or len(ids) == 1:
        return labels
    if kind == "container":
        rim = int(segment[np.argmax(points[:, 2])])
        labels[rim] = "E"
        return labels
    stats = {int(i): _stats(points[segment == i], len(points)) for i in ids}
    if kind == "tool":
        handle = int(segment[np.argmin(points[:, 0])])
        front = stats[handle].high[0] + FRONT_MARGIN_M
        for i, s in stats.items():
            if i != handle and s.low[0] > stats[handle].centroid[0] and s.centroid[0] > front:
                labels[i] = "E"
        return labels
    # device
    body = max(stats, key=lambda i: stats[i].share)
    front = stats[body].high[0]
    working = [i for i, s in stats.items() if i != body and s.centroid[0] > front]
    axis_z = max(stats[i].centroid[2] for i in working) if working else stats[body].centroid[2]
    triggers = [
        i
        for i, s in stats.items()
        if i != body
        and s.share < TRIGGER_MAX_SHARE
        and s.centroid[2] < axis_z - FRONT_MARGIN_M
        and s.centroid[0] > stats[body].centroid[0]
    ]
    if triggers:
        trigger = max(triggers, key=lambda i: stats[i].centroid[0])
        labels[trigger] = "A"
    for i in working:
        if labels[i] == "F":
            labels[i] = "E"
    return labels


@dataclass(frozen=True)
class _Stats:
    centroid: Array
    low: Array
    high: Array
    share: float


def _stats(points: Array, total: int) -> _Stats:
    # Percentiles, not extremes: a segment's border often holds a few points of its neighbour.
    return _Stats(
        points.mean(axis=0),
        np.percentile(points, 3, axis=0),
        np.percentile(points, 97, axis=0),
        len(points) / total,
    )
