"""Which way the hand approaches: the capability map's directions, and a use grasp's family.

The map gives a few world directions at the object (best first); a use grasp exists only in a
narrow family of directions round the object, so each map direction stands for the family
members nearest it (`approach_family`), in the object's frame: turning the object does not
lose its grasp, and the members' grasps are the same from layout to layout (`GraspStore`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from nlmanip.geometry import sphere_directions

Array = NDArray[np.float64]
#: The table is below: directions pointing up more than this cannot approach [unit z].
MAX_UPWARD = 0.2
#: A use grasp's family: object-frame approach directions all round the object, of which
#: those within this cone of a reachable capability-map direction are tried with it [deg].
FAMILY_DIRECTIONS = 60
FAMILY_CONE_DEG = 25.0
FAMILY = sphere_directions(FAMILY_DIRECTIONS)


def approach_family(map_directions: Array, rotation: Array, max_steep: float = 1.0) -> list[Array]:
    """Per capability-map direction (world, best first), the object-frame approach
    directions of the family (`FAMILY_DIRECTIONS` around the object) that lie within
    `FAMILY_CONE_DEG` of it and nearer it than any other map direction, the map's own first:
    the map ranks and prunes the family, it does not choose the one direction tried. Like the
    map's, the members point up at most `MAX_UPWARD` and, given `max_steep`, down at most
    that (unit z)."""
    family = rotation @ FAMILY.T  # (3, F): the family in the world
    cosines = map_directions @ family  # (M, F)
    nearest = np.argmax(cosines, axis=0)
    inside = cosines.max(axis=0) >= np.cos(np.radians(FAMILY_CONE_DEG))
    inside &= (family[2] <= MAX_UPWARD) & (np.abs(family[2]) <= max_steep)
    groups = []
    for m, d in enumerate(map_directions):
        members = FAMILY[(nearest == m) & inside]
        order = np.argsort(-(members @ (rotation.T @ d)))
        groups.append(np.vstack([(rotation.T @ d)[None], members[order]]))
    return groups


def family_rest(
    map_directions: Array, groups: list[Array], rotation: Array, max_steep: float = 1.0
) -> Array:
    """The family's members (object frame) in none of `groups`, within the same limits as
    `approach_family`'s, those nearest any of `map_directions` (world) first: where the map
    says little is reachable, the arm's IK may still reach what it left out."""
    seen = np.vstack(groups) if groups else np.zeros((0, 3))
    family = rotation @ FAMILY.T
    keep = (family[2] <= MAX_UPWARD) & (np.abs(family[2]) <= max_steep)
    if len(seen):
        keep &= np.min(np.linalg.norm(FAMILY[:, None] - seen[None], axis=2), axis=1) > 1e-6
    nearness = (map_directions @ family).max(axis=0) if len(map_directions) else -family[2]
    index = np.flatnonzero(keep)
    return FAMILY[index[np.argsort(-nearness[index], kind="stable")]]
