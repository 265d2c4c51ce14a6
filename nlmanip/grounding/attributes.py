"""Narrowing candidates by the words that describe them: colour, size, side, distance.

"the red mug" keeps the mugs whose scene `color` is red; "the big bowl" the largest; "the left
bowl" the one furthest on the viewer's left; "the nearest cup" the one closest to the viewer.
Words that describe nothing the scene records ("black" when no colours are given, "ceramic")
are left alone rather than guessed at.
"""

from __future__ import annotations

import numpy as np

from nlmanip.errors import GroundingError
from nlmanip.scene import COLORS, SceneObject
from nlmanip.stages.spatial import Viewpoint

_BIG = frozenset(
    {"big", "bigger", "biggest", "large", "larger", "largest", "tall", "taller", "tallest", "huge"}
)
_SMALL = frozenset(
    {"small", "smaller", "smallest", "little", "tiny", "short", "shorter", "shortest"}
)
_LEFT = frozenset({"left", "leftmost"})
_RIGHT = frozenset({"right", "rightmost"})
_NEAR = frozenset({"near", "nearest", "nearer", "closest", "closer", "front", "first"})
_FAR = frozenset({"far", "farthest", "furthest", "farther", "further", "back", "rear", "last"})
_MIDDLE = frozenset({"middle", "center", "centre", "central"})


def _size(o: SceneObject) -> float:
    from nlmanip.objectdb.extents import extent_of

    e = extent_of(o.entry.require_cloud())
    return float(np.prod(np.asarray(e.aabb_max) - np.asarray(e.aabb_min)))


def narrow(
    candidates: tuple[SceneObject, ...], attributes: tuple[str, ...], viewer: Viewpoint, noun: str
) -> tuple[tuple[SceneObject, ...], bool]:
    """Candidates the attributes allow, and whether any attribute was used to choose."""
    chosen = candidates
    used = False
    for word in attributes:
        if len(chosen) <= 1 and word not in COLORS:
            break
        if word in COLORS:
            coloured = [o for o in chosen if o.color is not None]
            if not coloured:
                continue
            kept = tuple(o for o in chosen if o.color == word)
            if not kept:
                there = ", ".join(f"{o.id} ({o.color or 'no colour'})" for o in candidates)
                raise GroundingError(
                    f"there is no {word} {noun}; here: {there}", [o.id for o in candidates]
                )
            chosen, used = kept, True
        elif word in _BIG | _SMALL:
            sizes = [_size(o) for o in chosen]
            pick = int(np.argmax(sizes) if word in _BIG else np.argmin(sizes))
            chosen, used = (chosen[pick],), True
        elif word in _LEFT | _RIGHT | _NEAR | _FAR | _MIDDLE:
            chosen, used = (_by_side(chosen, word, viewer),), True
    return chosen, used


def _by_side(objects: tuple[SceneObject, ...], word: str, viewer: Viewpoint) -> SceneObject:
    xy = np.array([o.pose.position[:2] for o in objects]) - np.asarray(viewer.position_xy)
    across = xy @ viewer.left
    along = xy @ viewer.forward
    if word in _LEFT:
        return objects[int(np.argmax(across))]
    if word in _RIGHT:
        return objects[int(np.argmin(across))]
    if word in _NEAR:
        return objects[int(np.argmin(np.linalg.norm(xy, axis=1)))]
    if word in _FAR:
        return objects[int(np.argmax(along))]
    order = np.argsort(across)
    return objects[int(order[len(order) // 2])]
