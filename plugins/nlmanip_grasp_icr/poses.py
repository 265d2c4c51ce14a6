"""Candidate hand poses around an object, and each finger's usable contacts for a pose.

A pose is an approach direction (the hand's +z in the object frame), a roll about it, an aim
point and a standoff: the palm faces the aim, that far clear of the object. For each pose a
finger may use the points it can reach (`nlmanip.stages.regions.reachable`), that the task
allows it (G1 / G2), that lie on the object's near half (fingers close across the middle,
they do not wrap round the back) and, for the poses evaluated in full, that it can get at
without its path going through the object.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from nlmanip.geometry import frame_along, sphere_directions
from nlmanip.objectdb.ply import LABEL_A, LABEL_E, LABEL_F
from nlmanip.stages.grasp import GraspRequest
from nlmanip.stages.regions import (
    allowed_mask,
    forbidden,
    graspable,
    near_forbidden,
    reachable,
    reachable_mask,
)
from nlmanip_grasp_icr.fingers import feasible

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

ROLLS = 4
#: Distances the palm keeps from the object [m]: close for a wrap, further to reach round.
STANDOFFS_M = (0.01, 0.04, 0.07)
#: Aim points beyond the allowed area's centroid (farthest-point samples).
EXTRA_AIMS = 4
#: About this many cloud points (evenly strided) rank hand poses; the chosen ones use all.
RANKING_POINTS = 800
#: Contacts lie up to this far beyond the aim point's depth [m].
NEAR_HALF_MARGIN_M = 0.01
#: A grasp needs this many fingertip contacts (the first finger, the thumb, among them),
#: or every finger of a hand with fewer (a gripper's two pads).
MIN_CONTACTS = 3
#: A pick's fingers within this of a forbidden area must not slide as they close [m].
SLIDE_RADIUS_M = 0.07
#: At most about this many of a finger's usable points are solved by IK per hand pose.
IK_POINTS = 240
#: A finger takes part only where it can reach this many allowed points.
MIN_SET_POINTS = 4


def min_contacts(names: list[str]) -> int:
    return min(MIN_CONTACTS, len(names))


@dataclass(frozen=True)
class HandPose:
    """The hand frame in the object frame (`rotation` columns: hand axes), the fingers that
    will touch with their usable point indices, a ranking score and the aim's depth; once
    refined, per finger the joint values (len(set), n) that take each usable point."""

    rotation: Array
    origin: Array
    fingers: tuple[str, ...]
    sets: tuple[IntArray, ...]
    score: int
    aim_depth: float
    joints: tuple[Array, ...] = ()

    def to_hand(self, points: Array) -> Array:
        return (points - self.origin) @ self.rotation


def allowed_area(request: GraspRequest, respect_labels: bool) -> NDArray[np.bool_]:
    labels = request.cloud.labels
    if not respect_labels:
        return np.ones(len(labels), bool)
    return labels == LABEL_F if request.task == "pick" else labels != LABEL_E


def aims(request: GraspRequest, respect_labels: bool) -> list[Array]:
    """The allowed area's centroid, the action area of a device to use, and points spread over
    the allowed area (farthest-point sampling), pulled halfway towards the centroid."""
    pts, labels = request.cloud.points_object, request.cloud.labels
    allowed = pts[allowed_area(request, respect_labels)]
    centroid = allowed.mean(axis=0)
    out = [centroid]
    if request.task == "use" and request.kind == "device" and (labels == LABEL_A).any():
        out.append(pts[labels == LABEL_A].mean(axis=0))
    picked = [int(np.argmin(np.linalg.norm(allowed - centroid, axis=1)))]
    d = np.linalg.norm(allowed - allowed[picked[0]], axis=1)
    for _ in range(EXTRA_AIMS):
        picked.append(int(np.argmax(d)))
        d = np.minimum(d, np.linalg.norm(allowed - allowed[picked[-1]], axis=1))
    out += [0.5 * (allowed[i] + centroid) for i in picked[1:]]
    return out


def usable_fingers(
    request: GraspRequest, sets: dict[str, IntArray], names: list[str], respect_labels: bool
) -> tuple[str, ...] | None:
    """Fingers able to take part: the thumb (first) and two others at least, and a device's
    trigger finger for its use. None when the pose cannot make a grasp."""
    usable = [n for n in names if len(sets[n]) >= MIN_SET_POINTS]
    if names[0] not in usable or len(usable) < min_contacts(names):
        return None
    trigger = request.hand.spec.trigger_finger
    if (
        request.task == "use"
        and request.kind == "device"
        and respect_labels
        and trigger not in usable
    ):
        return None
    return tuple(usable)


def finger_sets(
    request: GraspRequest,
    points_hand: Array,
    normals_hand: Array,
    aim_depth: float,
    respect_labels: bool,
    index: IntArray | None = None,
) -> dict[str, IntArray]:
    """Per finger: usable point indices (into the whole cloud; `index` maps a subsample)."""
    reach = reachable(request.hand, points_hand, normals_hand)
    near = points_hand[:, 2] <= aim_depth + NEAR_HALF_MARGIN_M
    reach = {f: i[near[i]] for f, i in reach.items()}
    if index is not None:
        reach = {f: index[i] for f, i in reach.items()}
    if not respect_labels:
        return reach
    trigger = request.hand.spec.trigger_finger
    sets = graspable(reach, request.cloud.labels, request.task, request.kind, trigger)
    margin = near_forbidden(
        request.cloud.points_object, request.cloud.labels, request.task, keep_out_m(request)
    )
    return {f: i[~margin[i]] for f, i in sets.items()}


def must_not_slide(request: GraspRequest) -> NDArray[np.bool_]:
    """Points where a finger must close into the surface rather than slide along it: all of
    them in a use (it must land on the trigger, off the nozzle); in a pick only those near a
    forbidden area — elsewhere a sliding finger still ends on free area, often wrapped tighter,
    and refusing it costs the drill the grasps that hold it in transport."""
    cloud = request.cloud
    if request.task == "use":
        return np.ones(len(cloud.labels), bool)
    return near_forbidden(cloud.points_object, cloud.labels, request.task, SLIDE_RADIUS_M)


def keep_off_tree(request: GraspRequest, respect_labels: bool) -> cKDTree | None:
    """The points no finger link may touch during a pick, or None: its A and E."""
    if not respect_labels or request.task != "pick":
        return None
    bad = forbidden(request.cloud.labels, request.task)
    return cKDTree(request.cloud.points_object[bad]) if bad.any() and not bad.all() else None


def keep_out_m(request: GraspRequest) -> float:
    """How far contacts keep from a forbidden area: the widest fingertip's radius."""
    return max(f.tip_radius_m for f in request.hand.spec.fingers)


def candidate_poses(
    request: GraspRequest, names: list[str], respect_labels: bool
) -> tuple[list[HandPose], int]:
    """All poses where a grasp is possible, with a cheap score; and how many were tried.

    Per aim and direction, every standoff and roll is tested in one batch: the cloud is put in
    all those hand frames at once and looked up in the reach grid together.
    """
    pts, nrm = request.cloud.points_object, request.cloud.normals_object
    directions = (
        request.approach_object if request.approach_object is not None else sphere_directions(20)
    )
    sx, sy, _ = request.hand.spec.palm_size_m
    sub = np.arange(0, len(pts), max(1, len(pts) // RANKING_POINTS))
    n_sub = nrm[sub]
    fingers = tuple(names)
    trigger = request.hand.spec.trigger_finger
    if respect_labels:
        allowed = allowed_mask(
            request.cloud.labels[sub], request.task, request.kind, fingers, trigger
        )
    else:
        allowed = np.ones((len(sub), len(fingers)), bool)
    need_trigger = respect_labels and request.task == "use" and request.kind == "device"
    trigger_k = fingers.index(trigger)
    rolled = np.stack(
        [
            np.stack([frame_along(d, 2 * np.pi * k / ROLLS) for k in range(ROLLS)])
            for d in directions
        ]
    )  # (directions, rolls, 3, 3)
    standoffs = np.asarray(STANDOFFS_M)
    out, tried = [], 0
    for aim in aims(request, respect_labels):
        for d, rotations in zip(directions, rolled, strict=True):
            depth = max(0.0, float(np.max((aim - pts) @ d)))
            # (rolls, N, 3) in a hand frame at the aim; each standoff only shifts z
            at_aim = (pts - aim) @ rotations
            normals = n_sub @ rotations
            shift = depth + standoffs  # (standoffs,)
            z = at_aim[None, :, :, 2] + shift[:, None, None]  # (standoffs, rolls, N)
            in_palm = (np.abs(at_aim[:, :, 0]) < sx / 2) & (np.abs(at_aim[:, :, 1]) < sy / 2)
            clear = ~np.any(in_palm[None] & (z < 0.003), axis=2)  # (standoffs, rolls)
            if request.support is not None:
                clear &= _palm_above(request, rotations, aim - d * shift[:, None])
            tried += clear.size
            si, ri = np.nonzero(clear)
            if len(si) == 0:
                continue
            ph = at_aim[ri][:, sub]  # (poses, n, 3)
            ph[:, :, 2] += shift[si][:, None]
            n = len(sub)
            mask = reachable_mask(
                request.hand, ph.reshape(-1, 3), normals[ri].reshape(-1, 3)
            ).reshape(len(si), n, -1)
            mask &= allowed[None]
            mask &= (ph[:, :, 2] <= (shift[si] + NEAR_HALF_MARGIN_M)[:, None])[:, :, None]
            counts = mask.sum(axis=1)  # (poses, fingers)
            usable = counts >= MIN_SET_POINTS
            ok = usable[:, 0] & (usable.sum(axis=1) >= min_contacts(names))
            if need_trigger:
                ok &= usable[:, trigger_k]
            for p in np.flatnonzero(ok):
                keep = np.flatnonzero(usable[p])
                aim_depth = float(shift[si[p]])
                out.append(
                    HandPose(
                        rotations[ri[p]],
                        aim - d * aim_depth,
                        tuple(names[k] for k in keep),
                        tuple(sub[mask[p, :, k]] for k in keep),
                        int(np.minimum(counts[p, keep], 50).sum()),
                        aim_depth,
                    )
                )
    return out, tried


def _palm_above(request: GraspRequest, rotations: Array, origins: Array) -> NDArray[np.bool_]:
    """Per standoff and roll (len(origins), len(rotations)): the palm box stays above the
    support plane."""
    assert request.support is not None
    sx, sy, sz = request.hand.spec.palm_size_m
    corners = np.array(
        [[x, y, z] for x in (-sx / 2, sx / 2) for y in (-sy / 2, sy / 2) for z in (-sz, 0.0)]
    )
    local = np.einsum("rij,cj->rci", rotations, corners)  # (rolls, corners, 3)
    heights = request.support.height_m(local[None] + origins[:, None, None, :])
    return np.asarray(heights.min(axis=2) >= 0.0)


def refine(
    request: GraspRequest,
    pose: HandPose,
    names: list[str],
    respect_labels: bool,
    tree: cKDTree,
    sweep: bool = True,
    keep_off: cKDTree | None = None,
) -> HandPose | None:
    """`pose` with sets recomputed on the whole cloud and cut to points each finger can take
    with a collision-free IK solution (a mug's inner wall is in reach, but not through the
    wall) — with `sweep`, also reached clear from open — with those solutions."""
    pts, nrm = request.cloud.points_object, request.cloud.normals_object
    points_hand, normals_hand = pose.to_hand(pts), nrm @ pose.rotation
    sets = finger_sets(request, points_hand, normals_hand, pose.aim_depth, respect_labels)
    joints: dict[str, Array] = {}
    trigger = request.hand.spec.trigger_finger
    lost = 0
    slides = must_not_slide(request) if respect_labels else None
    # the thumb and the trigger first: without them the pose is dead, and the IK spared
    for finger in sorted(names, key=lambda n: (n != names[0], n != trigger)):
        s = sets[finger]
        if len(s) < MIN_SET_POINTS:
            lost += 1
            if finger == names[0] or len(names) - lost < min_contacts(names):
                return None
            continue
        # a big object's set runs to thousands of points: solve an even spread of them
        s = s[:: max(1, len(s) // IK_POINTS)]
        ok, q = feasible(
            request.hand,
            finger,
            points_hand[s],
            normals_hand[s],
            pose.rotation,
            pose.origin,
            tree,
            close_into=None if slides is None else slides[s],
            sweep=sweep,
            support=request.support,
            keep_off=keep_off,
        )
        sets[finger], joints[finger] = s[ok], q[ok]
        if ok.sum() < MIN_SET_POINTS:
            lost += 1
            if finger == names[0] or len(names) - lost < min_contacts(names):
                return None
    used = usable_fingers(request, sets, names, respect_labels)
    if used is None:
        return None
    return replace(
        pose,
        fingers=used,
        sets=tuple(sets[n] for n in used),
        joints=tuple(joints[n] for n in used),
    )
