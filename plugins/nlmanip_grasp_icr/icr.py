"""Independent Contact Regions (Roa & Suárez, 2009) on a labelled cloud.

1. Prototype: one contact per finger from its graspable set, in force closure: every
   combination of a few well-spread candidates per finger scored at once, then per-finger moves.
2. Regions: with the prototype's wrench space and a search radius ρ < ε, a point joins finger
   i's region if for *every* hull facet spanned by finger i's wrenches at least one of the
   point's primitive wrenches lies beyond that facet's hyperplane moved to distance ρ from the
   origin. Then any choice of one contact per region keeps a ball of radius ρ inside the wrench
   space — force closure with ε ≥ ρ. Regions grow from the prototype contact over the cloud's
   neighbour graph, so each stays one connected patch.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.sparse.csgraph import connected_components

from nlmanip_grasp_icr.quality import DIRECTIONS, ContactModel, hull_facets

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
#: Search radius as a share of the prototype's ε (Roa & Suárez's trade-off of size and quality).
RHO_SHARE = 0.3
#: Candidate combinations scored at once for a prototype, and rounds of per-finger moves.
COMBINATIONS = 1500
LOCAL_ROUNDS = 2
LOCAL_CANDIDATES = 96
#: Largest distance of a region point from its prototype contact [m].
REGION_RADIUS_M = 0.03


@dataclass(frozen=True)
class Regions:
    """Per finger (in order): prototype contact index, region indices; and the prototype ε."""

    prototype: tuple[int, ...]
    regions: tuple[IntArray, ...]
    epsilon: float


def _spread(s: IntArray, points: Array, k: int) -> IntArray:
    """Up to `k` members of `s` spread over its extent (farthest-point sampling)."""
    chosen = [int(s[0])]
    d = np.linalg.norm(points[s] - points[s[0]], axis=1)
    while len(chosen) < min(k, len(s)):
        nxt = int(np.argmax(d))
        chosen.append(int(s[nxt]))
        d = np.minimum(d, np.linalg.norm(points[s] - points[s[nxt]], axis=1))
    return np.array(chosen)


#: Directions the ranking bound uses (fewer rank worse: 128 lose the drill's use grasp).
RANKING_DIRECTIONS = DIRECTIONS.T.copy()


def _reach(wrenches: Array) -> Array:
    """Per contact, how far its wrenches reach along each ranking direction:
    (n, per_contact, 6) → (n, D). A grasp's support function is the maximum of its contacts'
    reaches, so scoring every combination needs each candidate's dot products only once."""
    return (wrenches @ RANKING_DIRECTIONS).max(axis=1)


def _bound(reaches: Array) -> Array:
    """Support-function bound of ε of many grasps from their contacts' reaches:
    (G, contacts, D) → (G,)."""
    return reaches.max(axis=1).min(axis=1)


def prototype(
    sets: list[IntArray],
    points: Array,
    normals: Array,
    model: ContactModel,
    preference: list[Array] | None = None,
) -> tuple[list[int], float]:
    """A force-closure choice of one point per set, or ([], 0), and its exact ε (8 edges).

    Deterministic: every combination of a few candidates per finger (its preferred points, or
    points spread over its set) is scored at once by the support-function bound, then each
    finger in turn moves to its best point with the others held. Only the winner pays for an
    exact 6-D hull.
    """
    per = max(2, round(COMBINATIONS ** (1 / len(sets))))
    if preference is None:
        spread = [_spread(s, points, per) for s in sets]
    else:  # the finger's own favourites (how squarely it presses there), kept spread apart
        spread = []
        for s, pref in zip(sets, preference, strict=True):
            top = s[np.argsort(-pref)[: 4 * per]]
            spread.append(_spread(top, points, per))
    # ranking uses 4-edge pyramids: a quarter of the work, and only the winner needs 8
    reach = [_reach(model.wrenches(points[c], normals[c], 4)) for c in spread]
    grids = np.stack(np.meshgrid(*[np.arange(len(c)) for c in spread], indexing="ij"), -1).reshape(
        -1, len(sets)
    )
    scores = _bound(np.stack([reach[i][grids[:, i]] for i in range(len(sets))], axis=1))
    if scores.max() <= 0:
        return [], 0.0
    best = [int(spread[i][grids[int(np.argmax(scores)), i]]) for i in range(len(sets))]
    # each finger's moves are scored over at most LOCAL_CANDIDATES of its points, evenly strided
    thinned = [s[:: max(1, len(s) // LOCAL_CANDIDATES)] for s in sets]
    # a candidate's reach does not change from round to round: worked out once
    reaches = [_reach(model.wrenches(points[s], normals[s], 4)) for s in thinned]  # (len(s), D)
    for _ in range(LOCAL_ROUNDS):
        for i, s in enumerate(thinned):
            others = [b for j, b in enumerate(best) if j != i]
            mine = reaches[i]
            if others:
                fixed = _reach(model.wrenches(points[others], normals[others], 4)).max(axis=0)
                mine = np.maximum(mine, fixed[None])
            best[i] = int(s[int(np.argmax(mine.min(axis=1)))])
    return best, model.epsilon(points[best], normals[best])


def grow_regions(
    sets: list[IntArray],
    proto: list[int],
    points: Array,
    normals: Array,
    model: ContactModel,
    neighbours: IntArray,
) -> Regions:
    """The independent contact regions around `proto` (see module docstring)."""
    wrenches = model.wrenches(points[proto], normals[proto]).reshape(-1, 6)
    hull = hull_facets(wrenches)
    if hull is None or hull[1].min() <= 0:
        return Regions(tuple(proto), tuple(np.array([p]) for p in proto), 0.0)
    facet_normals, distances, simplices = hull
    eps = float(distances.min())
    rho = RHO_SHARE * eps
    per = model.per_contact()
    owner = simplices // per  # finger of each facet vertex
    regions = []
    for i, s in enumerate(sets):
        # a region is a patch round its prototype contact: farther points need not be tested
        s = s[np.linalg.norm(points[s] - points[proto[i]], axis=1) <= REGION_RADIUS_M]
        facets = np.flatnonzero(np.any(owner == i, axis=1))
        w = model.wrenches(points[s], normals[s])
        # (points, facets): a matrix product, much faster than the equivalent einsum
        reach = (w.reshape(-1, 6) @ facet_normals[facets].T).reshape(len(s), per, -1).max(axis=1)
        ok = np.all(reach >= rho, axis=1)
        ok[np.searchsorted(s, proto[i])] = True  # the prototype itself always belongs
        regions.append(_connected(s[ok], proto[i], neighbours))
    return Regions(tuple(proto), tuple(regions), eps)


def _connected(members: IntArray, seed: int, neighbours: IntArray) -> IntArray:
    """Members connected to `seed` through neighbour pairs that stay within the member set."""
    if len(members) <= 1:
        return members
    from scipy.sparse import coo_matrix

    n = int(max(members.max(), neighbours.max(initial=0))) + 1
    member = np.zeros(n, bool)
    member[members] = True
    inside = neighbours[member[neighbours[:, 0]] & member[neighbours[:, 1]]]
    graph = coo_matrix((np.ones(len(inside)), (inside[:, 0], inside[:, 1])), shape=(n, n))
    _, component = connected_components(graph, directed=False)
    return members[component[members] == component[seed]]


def central(region: IntArray, points: Array) -> list[int]:
    """Region points ordered from the most central (nearest the region's centroid) outwards."""
    d = np.linalg.norm(points[region] - points[region].mean(axis=0), axis=1)
    return [int(region[k]) for k in np.argsort(d)]
