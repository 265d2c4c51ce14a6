"""Goal poses from a semantic field: sample, keep what can stand there, rank by weight.

A candidate is kept when the active object, upright at its current yaw, stands on a support —
the table, or the reference's support surface for `on` / `inside_of` — without its footprint
overlapping any other object's (oriented rectangles in the table plane). Where the table has no
room anywhere in the field, a place wholly on a tray or a plate standing there is taken instead.
`above` is a held pose over the reference, checked against nothing it could rest on.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from nlmanip.border import checked_samples, checked_weights
from nlmanip.errors import NotExecutable
from nlmanip.geometry import Pose, quaternion_from_yaw, rotation_matrix
from nlmanip.relations import direction_xy, relation_holds
from nlmanip.scene import Reach, Table
from nlmanip.stages.spatial import (
    GoalPose,
    Placement,
    SemanticField,
    Viewpoint,
    named_references,
)

Array = NDArray[np.float64]
#: Footprints must keep this far apart [m].
CLEARANCE_M = 0.01
DEFAULT_CANDIDATES = 100
DEFAULT_KEEP = 10
#: Each retry draws from the field with its spread scaled by the next factor.
SPREADS = (1.0, 2.0, 3.0)
#: Standing it on a tray or a plate in the field draws this many times the candidates.
ONTO_SUPPORT_DRAWS = 4
#: ... and keeps its footprint this far in from the edge of the surface it stands on: the
#: cloud's flat patch reaches to a tray's walls, and the set-down keeps 1 cm from them [m].
RIM_M = 0.02


def _corners(
    center: Array, yaw: Array, half: tuple[float, float], offset: tuple[float, float]
) -> Array:
    """Footprint corners (N, 4, 2) of rectangles `half` around `offset` in each object frame."""
    hx, hy = half[0] + CLEARANCE_M / 2, half[1] + CLEARANCE_M / 2
    local = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]]) + np.asarray(offset)
    c, s = np.cos(yaw), np.sin(yaw)
    rot = np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)  # (N, 2, 2)
    return np.einsum("nij,kj->nki", rot, local) + center[:, None, :]


def _overlap(a: Array, b: Array) -> NDArray[np.bool_]:
    """Separating-axis test between rectangles a (N, 4, 2) and one rectangle b (4, 2)."""
    hit = np.ones(len(a), bool)
    for poly in (a, np.broadcast_to(b, a.shape)):
        for k in range(2):
            edge = poly[:, k + 1] - poly[:, k]
            axis = np.stack([-edge[:, 1], edge[:, 0]], -1)
            pa = np.einsum("nkj,nj->nk", a, axis)
            pb = np.einsum("nkj,nj->nk", np.broadcast_to(b, a.shape), axis)
            separated = (pa.max(1) < pb.min(1)) | (pb.max(1) < pa.min(1))
            hit &= ~separated
    return hit


def _footprint(p: Placement) -> Array:
    yaw = np.array([p.pose.yaw_rad])
    origin = np.asarray(p.pose.position[:2], float)[None, :]
    return _corners(origin, yaw, p.extent.half_size_xy, p.extent.center_xy)[0]


def sample_goals(
    field: SemanticField,
    active: Placement,
    reference: Placement,
    others: list[Placement],
    table: Table,
    rng: np.random.Generator,
    reach: Reach | None = None,
    viewer: Viewpoint | None = None,
    candidates: int = DEFAULT_CANDIDATES,
    keep: int = DEFAULT_KEEP,
    reference_2: Placement | None = None,
    distance_m: float | None = None,
) -> list[GoalPose]:
    """Up to `keep` goal poses of `active`, best first; `NotExecutable` when none fits.

    Goals outside the robot's `reach` (distance from the base in the table plane) are dropped,
    and so are those where the relation would not count as done (`relation_holds`, the
    contract's end-state test), so every goal returned is one the simulator will accept.
    While fewer than `keep` of the field's own draw fit, the draw widens (`SPREADS`) and the
    wider draw's goals join them: on a crowded table the free spot is often a little farther
    out, and the few that fit near the reference may all be ones the arm cannot set the
    object down at (a neighbour in the way of the hand). All are ranked by the field's own
    weight, so the nearest-to-ideal place still comes first.
    """
    limits = reach or Reach()
    rejected: dict[str, int] = {}
    quat = quaternion_from_yaw(active.pose.yaw_rad)
    found: list[GoalPose] = []
    # only where the table has no room anywhere in the field does the object go up onto a
    # tray or a plate standing there, as a person would
    tiers = [False, True] if _may_stand_on_supports(field, others, active) else [False]
    for onto in tiers:
        for spread in SPREADS:
            drawn = field.widened(spread)
            # a tray's top is a small part of the field: drawn more densely to find room there
            n = candidates * (ONTO_SUPPORT_DRAWS if onto else 1)
            points = checked_samples(drawn.sample(n, rng), n, drawn)
            origins, ok = _fitting(
                points, field, active, (reference, reference_2), others, table, limits, viewer,
                rejected if not onto else {}, distance_m, onto,
            )  # fmt: skip
            weights = checked_weights(field.weight(points[:, :2]), len(points), field)
            order = [i for i in np.argsort(-weights) if ok[i]][: keep - len(found)]
            found += [
                GoalPose(
                    Pose((float(origins[i, 0]), float(origins[i, 1]), float(points[i, 2])), quat),
                    float(weights[i]),
                )
                for i in order
            ]
            if len(found) >= keep:
                break
        if found:
            return sorted(found, key=lambda g: -g.weight)
    second = None if reference_2 is None else reference_2.object_id
    refs = named_references(reference.object_id, second)
    raise NotExecutable(_no_room(field.relation, active, refs, limits, rejected))


def _fitting(
    points: Array,
    field: SemanticField,
    active: Placement,
    references: tuple[Placement, Placement | None],
    others: list[Placement],
    table: Table,
    limits: Reach,
    viewer: Viewpoint | None,
    rejected: dict[str, int],
    distance_m: float | None = None,
    onto_supports: bool = False,
) -> tuple[Array, NDArray[np.bool_]]:
    """The active object's frame origins (N, 2) for sampled footprint centres `points`, and
    which of them fit; each misfit is counted in `rejected` under the first reason it fails.
    `references`: the reference and, for `between`, the second one. `onto_supports`: a
    footprint wholly on the surface of a support standing there (a tray, a plate) fits on
    it, and its point's height (`points[:, 2]`) becomes that surface's."""
    reference, reference_2 = references
    yaw = active.pose.yaw_rad
    r = rotation_matrix(quaternion_from_yaw(yaw))[:2, :2]
    # the sampled point is where the object's footprint centre goes; its frame origin is offset
    origins = points[:, :2] - r @ np.asarray(active.extent.center_xy)
    rects = _corners(
        origins, np.full(len(points), yaw), active.extent.half_size_xy, active.extent.center_xy
    )
    relation = field.relation
    ok = np.ones(len(points), bool)

    def reject(fits: NDArray[np.bool_], reason: str) -> None:
        nonlocal ok
        failed = int((ok & ~fits).sum())
        if failed:
            rejected[reason] = rejected.get(reason, 0) + failed
        ok &= fits

    radius = np.linalg.norm(points[:, :2], axis=1)
    reject((radius >= limits.min_m) & (radius <= limits.max_m), "out of reach")
    on_reference = relation in ("on", "inside_of")
    beneath = relation in ("below", "under")
    if field.resting and not on_reference:
        half_table = np.asarray(table.size[:2]) / 2
        reject(
            np.all(np.abs(rects - np.asarray(table.center[:2])) <= half_table, axis=(1, 2)),
            "off the table",
        )
    if on_reference:
        fully = relation == "inside_of"
        reject(_within_support(points[:, :2], reference, active, fully), "off the support")
    if beneath:
        reject(_between_legs(rects, reference), f"not between the legs of {reference.object_id}")
    blockers = [o for o in others if o.object_id != active.object_id]
    if on_reference or relation == "above" or beneath:
        blockers = [o for o in blockers if o.object_id != reference.object_id]
    if relation == "above":  # a held object passes over anything lower than it
        bottom = field.z_m + active.extent.aabb_min[2]
        blockers = [o for o in blockers if o.top_z > bottom]
    stands_on: dict[str, NDArray[np.bool_]] = {}
    if onto_supports:
        for other in blockers:
            if _may_stand_on(other, active):
                on_it = _within_support(points[:, :2], other, active, True, RIM_M)
                stands_on[other.object_id] = on_it
                points[on_it, 2] = other.support_z
    for other in blockers:
        clear = ~_overlap(rects, _footprint(other)) | stands_on.get(other.object_id, False)
        reject(clear, f"overlap {other.object_id}")
    counted = ok.copy()
    quat = quaternion_from_yaw(yaw)
    for i in np.flatnonzero(ok):
        pose = Pose((float(origins[i, 0]), float(origins[i, 1]), float(points[i, 2])), quat)
        moved = Placement(active.object_id, pose, active.extent, active.kind)
        counted[i] = relation_holds(
            relation, moved, reference, viewer, start=active, reference_2=reference_2,
            distance_m=distance_m,
        )  # fmt: skip
    reject(counted, "would not count as done")
    return origins, ok


def clear_of_others(
    active: Placement, origins_xy: Array, yaw_rad: float, others: list[Placement]
) -> NDArray[np.bool_]:
    """Which frame origins (N, 2) put `active`, turned to `yaw_rad`, with its footprint
    `CLEARANCE_M` from every one of `others`' (itself among them is skipped)."""
    origins = np.asarray(origins_xy, float).reshape(-1, 2)
    rects = _corners(
        origins, np.full(len(origins), yaw_rad), active.extent.half_size_xy,
        active.extent.center_xy,
    )  # fmt: skip
    clear = np.ones(len(origins), bool)
    for other in others:
        if other.object_id != active.object_id:
            clear &= ~_overlap(rects, _footprint(other))
    return clear


def _may_stand_on(support: Placement, active: Placement) -> bool:
    """Whether `active` could stand on `support`'s surface: a support whose surface is wider
    than the active object's footprint."""
    if support.kind != "support" or support.object_id == active.object_id:
        return False
    (x0, y0), (x1, y1) = support.extent.support_min_xy, support.extent.support_max_xy
    hx, hy = active.extent.half_size_xy
    room = 2 * RIM_M
    return 2 * hx + room <= x1 - x0 and 2 * hy + room <= y1 - y0


def _may_stand_on_supports(
    field: SemanticField, others: list[Placement], active: Placement
) -> bool:
    """Whether the relation leaves the object resting beside its reference (not on, in, under
    or above it) and some other object is a support it could stand on."""
    beside = field.relation not in ("on", "inside_of", "below", "under", "above")
    return field.resting and beside and any(_may_stand_on(o, active) for o in others)


def at_distance(
    field: SemanticField, reference: Placement, viewer: Viewpoint | None, distance_m: float
) -> SemanticField:
    """The field re-centred at a measured distance from the reference ("10 cm left of the
    mug"): along the relation's direction, or as the radius of close_to / far_from; the
    model's spread is kept. Other relations have no direction to measure along: unchanged."""
    direction = direction_xy(field.relation, viewer)
    if direction is not None:
        mean = reference.center_xy + direction * distance_m
        return replace(field, mean_xy=(float(mean[0]), float(mean[1])))
    if field.radius_m > 0:
        return replace(field, radius_m=distance_m)
    return field


def _no_room(
    relation: str, active: Placement, ref: str, limits: Reach, rejected: dict[str, int]
) -> str:
    """Why no sampled place fits, commonest reason first, and what would make room; `ref`
    names the reference(s)."""
    reasons = sorted(rejected.items(), key=lambda kv: -kv[1])
    said = ", ".join(f"{n} {why}" for why, n in reasons)
    rel = relation.replace("_", " ")
    commonest = reasons[0][0] if reasons else ""
    if commonest == "out of reach":
        hint = f"the robot reaches {limits.min_m:.2f}–{limits.max_m:.2f} m: move {ref} closer"
    elif commonest.startswith("overlap "):
        hint = f"move {commonest[8:]} out of the way"
    else:
        hint = f"try another relation to {ref}"
    return (
        f"no room for {active.object_id} {rel} {ref}: none of {sum(rejected.values())} "
        f"sampled places fits, even drawn {SPREADS[-1]:g}× wider ({said}); {hint}"
    )


def _in_frame_of(reference: Placement, points_xy: Array) -> Array:
    """World table-plane points (N, 2) in the reference's own frame, its xy only."""
    inverse = np.linalg.inv(reference.pose.matrix())
    homogeneous = np.column_stack([points_xy, np.zeros(len(points_xy)), np.ones(len(points_xy))])
    return np.asarray((homogeneous @ inverse.T)[:, :2])


def _between_legs(rects: Array, reference: Placement) -> NDArray[np.bool_]:
    """Footprints (N, 4, 2) that fit in the room beneath the reference between its legs; a
    side with no leg is open, and the object may stick out there."""
    e = reference.extent
    if e.under_span_min_xy is None or e.under_span_max_xy is None:
        return ~_overlap(rects, _footprint(reference))  # no span known: keep off its footprint
    local = _in_frame_of(reference, rects.reshape(-1, 2))
    lo, hi = np.array(e.under_span_min_xy), np.array(e.under_span_max_xy)
    open_lo = lo <= np.array(e.aabb_min[:2]) + 1e-6
    open_hi = hi >= np.array(e.aabb_max[:2]) - 1e-6
    lo = np.where(open_lo, -np.inf, lo)
    hi = np.where(open_hi, np.inf, hi)
    inside = np.all((local >= lo) & (local <= hi), axis=1)
    return np.asarray(inside.reshape(rects.shape[:2]).all(axis=1))


def _within_support(
    points_xy: Array, reference: Placement, active: Placement, fully: bool, margin_m: float = 0.0
) -> NDArray[np.bool_]:
    """Candidates whose footprint centre (or, `fully`, whole footprint, `margin_m` in from the
    surface's edge) is on the reference's support surface."""
    local = _in_frame_of(reference, points_xy)
    (x0, y0), (x1, y1) = reference.extent.support_min_xy, reference.extent.support_max_xy
    hx, hy = active.extent.half_size_xy
    mx, my = (hx + margin_m, hy + margin_m) if fully else (0.0, 0.0)
    if fully and (2 * mx > x1 - x0 + 0.01 or 2 * my > y1 - y0 + 0.01):
        raise NotExecutable(
            f"{active.object_id} does not fit inside {reference.object_id} "
            f"({2 * max(mx, my) * 100:.0f} cm across, the opening is "
            f"{min(x1 - x0, y1 - y0) * 100:.0f} cm)"
        )
    return (
        (local[:, 0] >= x0 + mx)
        & (local[:, 0] <= x1 - mx)
        & (local[:, 1] >= y0 + my)
        & (local[:, 1] <= y1 - my)
    )
