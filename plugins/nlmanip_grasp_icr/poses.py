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
from nlmanip.stages.hand import Finger
from nlmanip.stages.regions import (
    allowed_mask,
    forbidden,
    graspable,
    near_forbidden,
    press_face,
    reachable,
    reachable_mask,
)
from nlmanip_grasp_icr.fingers import feasible

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

ROLLS = 4
#: Approach directions all round an object alone in free space; a device's use grasp is a
#: narrow family, which 20 directions miss.
FREE_SPACE_DIRECTIONS = 20
DEVICE_DIRECTIONS = 60
#: A device's use turns the hand finer about its approach: the trigger finger must meet a
#: trigger 1-2 cm wide, and a quarter turn puts it off.
DEVICE_ROLLS = 12
#: How far towards the fingers' side of the palm the trigger sits in a trigger-aligned pose
#: (`trigger_aims`), hand x [m]: on the palm's middle line and up to the fingers' bases.
TRIGGER_DEPTHS_M = (0.0, 0.02, 0.04)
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
#: The palm keeps this far from the areas the task forbids, measured out from its face [m],
#: over its footprint widened by `PALM_MARGIN_M`: closing fingers draw the object onto the
#: palm and turn it 7-25° in the hand (the spray's nozzle ended pressed into the palm at 48 N),
#: so the 3 mm the palm keeps from everything else is no distance from E.
PALM_KEEP_OFF_M = 0.015
PALM_MARGIN_M = 0.01
#: A pick's fingers within this of a forbidden area must not slide as they close [m].
SLIDE_RADIUS_M = 0.07
#: A trigger finger's tip must move into the trigger's face within this angle as it closes
#: further [deg], measured over this share of its way from open to the contact.
PRESS_ALIGN_DEG = 45.0
PRESS_STEP = 0.1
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


def presses_trigger(request: GraspRequest, respect_labels: bool) -> bool:
    """Whether the grasp is a device's use, whose trigger finger must press its A."""
    return respect_labels and request.task == "use" and request.kind == "device"


def usable_fingers(
    request: GraspRequest, sets: dict[str, IntArray], names: list[str], respect_labels: bool
) -> tuple[str, ...] | None:
    """Fingers able to take part: the thumb (first) and two others at least, and a device's
    trigger finger for its use. None when the pose cannot make a grasp."""
    usable = [n for n in names if len(sets[n]) >= MIN_SET_POINTS]
    if names[0] not in usable or len(usable) < min_contacts(names):
        return None
    trigger = request.hand.spec.trigger_finger
    if presses_trigger(request, respect_labels) and trigger not in usable:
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
    all those hand frames at once and looked up in the reach grid together. A device's use
    also tries, per roll, aims that put its trigger in the trigger finger's plane
    (`trigger_aims`), and twice the rolls: its grasp is one narrow family, not any pose near
    the body.
    """
    pts, nrm = request.cloud.points_object, request.cloud.normals_object
    need_trigger = presses_trigger(request, respect_labels)
    directions = (
        request.approach_object
        if request.approach_object is not None
        else sphere_directions(DEVICE_DIRECTIONS if need_trigger else FREE_SPACE_DIRECTIONS)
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
    trigger_k = fingers.index(trigger)
    bad = forbidden(request.cloud.labels, request.task) if respect_labels else None
    if bad is not None and not bad.any():
        bad = None
    rolls = DEVICE_ROLLS if need_trigger else ROLLS
    rolled = np.stack(
        [
            np.stack([frame_along(d, 2 * np.pi * k / rolls) for k in range(rolls)])
            for d in directions
        ]
    )  # (directions, rolls, 3, 3)
    standoffs = np.asarray(STANDOFFS_M)
    fixed = [np.repeat(a[None], rolls, axis=0) for a in aims(request, respect_labels)]
    # poses are listed aim by aim, direction by direction within each: ties in score keep
    # that order, whichever loop runs outside
    by_aim: list[list[HandPose]] = [[] for _ in range(len(fixed) + len(TRIGGER_DEPTHS_M))]
    tried = 0
    for d, rotations in zip(directions, rolled, strict=True):
        cloud_in_rolls = pts @ rotations  # (rolls, N, 3), shared by every aim
        along = pts @ d
        normals = n_sub @ rotations
        own = trigger_aims(request, rotations) if need_trigger else []
        for aim_k, aim in enumerate(fixed + own):
            # aim (rolls, 3): where each roll's palm centre line meets the object
            depth = np.maximum(0.0, (aim @ d) - along.min())
            # (rolls, N, 3) in a hand frame at the aim; each standoff only shifts z
            at_aim = cloud_in_rolls - np.einsum("rj,rjk->rk", aim, rotations)[:, None]
            shift = depth[None] + standoffs[:, None]  # (standoffs, rolls)
            in_palm = (np.abs(at_aim[:, :, 0]) < sx / 2) & (np.abs(at_aim[:, :, 1]) < sy / 2)
            # the palm is clear when the object's nearest point over it stays 3 mm off
            nearest = np.where(in_palm, at_aim[:, :, 2], np.inf).min(axis=1)  # (rolls,)
            clear = nearest[None] + shift >= 0.003  # (standoffs, rolls)
            if bad is not None:
                wide = (np.abs(at_aim[:, :, 0]) < sx / 2 + PALM_MARGIN_M) & (
                    np.abs(at_aim[:, :, 1]) < sy / 2 + PALM_MARGIN_M
                )
                nearest_bad = np.where(wide & bad[None], at_aim[:, :, 2], np.inf).min(axis=1)
                clear &= nearest_bad[None] + shift >= PALM_KEEP_OFF_M
            origins = aim[None] - d[None, None] * shift[:, :, None]  # (standoffs, rolls, 3)
            if request.support is not None:
                clear &= _palm_above(request, rotations, origins)
            tried += clear.size
            si, ri = np.nonzero(clear)
            if len(si) == 0:
                continue
            ph = at_aim[:, sub][ri]  # (poses, n, 3)
            ph[:, :, 2] += shift[si, ri][:, None]
            n = len(sub)
            mask = reachable_mask(
                request.hand, ph.reshape(-1, 3), normals[ri].reshape(-1, 3)
            ).reshape(len(si), n, -1)
            mask &= allowed[None]
            mask &= (ph[:, :, 2] <= (shift[si, ri] + NEAR_HALF_MARGIN_M)[:, None])[:, :, None]
            counts = mask.sum(axis=1)  # (poses, fingers)
            usable = counts >= MIN_SET_POINTS
            ok = usable[:, 0] & (usable.sum(axis=1) >= min_contacts(names))
            if need_trigger:
                ok &= usable[:, trigger_k]
            for p in np.flatnonzero(ok):
                keep = np.flatnonzero(usable[p])
                by_aim[aim_k].append(
                    HandPose(
                        rotations[ri[p]],
                        origins[si[p], ri[p]],
                        tuple(names[k] for k in keep),
                        tuple(sub[mask[p, :, k]] for k in keep),
                        int(np.minimum(counts[p, keep], 50).sum()),
                        float(shift[si[p], ri[p]]),
                    )
                )
    out = [pose for poses in by_aim for pose in poses]
    return out, tried


def trigger_aims(request: GraspRequest, rotations: Array) -> list[Array]:
    """Per roll (rotations (rolls, 3, 3)), aims that put the front of the device's A in the
    trigger finger's closing plane, `TRIGGER_DEPTHS_M` towards the fingers from the palm's
    middle: the thumb and the other fingers then close round the body behind it. Without
    them a pose's aim is the body's middle, and the trigger finger, 3.6 cm off it, passes
    above or below a trigger 1-2 cm tall."""
    cloud = request.cloud
    front = press_face(cloud.labels, cloud.normals_object, cloud.points_object)
    if not front.any():
        return []
    target = cloud.points_object[front].mean(axis=0)
    across = request.hand.spec.finger(request.hand.spec.trigger_finger).base_position_m[1]
    return [
        target - rotations[:, :, 1] * across - rotations[:, :, 0] * depth
        for depth in TRIGGER_DEPTHS_M
    ]


def _palm_above(request: GraspRequest, rotations: Array, origins: Array) -> NDArray[np.bool_]:
    """Per standoff and roll (origins (standoffs, rolls, 3)): the palm box stays above the
    support plane."""
    assert request.support is not None
    sx, sy, sz = request.hand.spec.palm_size_m
    corners = np.array(
        [[x, y, z] for x in (-sx / 2, sx / 2) for y in (-sy / 2, sy / 2) for z in (-sz, 0.0)]
    )
    local = np.einsum("rij,cj->rci", rotations, corners)  # (rolls, corners, 3)
    heights = request.support.height_m(local[None] + origins[:, :, None, :])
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
    presses = presses_trigger(request, respect_labels)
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
        if finger == trigger and presses:
            ok &= presses_into(request.hand.spec.finger(finger), q, normals_hand[s])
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


def presses_into(finger: Finger, q: Array, normals_hand: Array) -> NDArray[np.bool_]:
    """Per joint row of `q` (n, dof), whether closing the finger further from there moves its
    tip into the surface (outward `normals_hand` (n, 3)) within `PRESS_ALIGN_DEG`: a trigger
    finger touching the trigger's front while its tip moves along it slides off instead of
    pulling it (the spray's unpressed triggers had 0.15-0.5 of their motion into the face)."""
    lo, hi = finger.limits()
    further = np.clip(q + PRESS_STEP * (q - finger.open_q()), lo, hi)
    motion = finger.tip_centres(further) - finger.tip_centres(q)
    length = np.maximum(np.linalg.norm(motion, axis=1), 1e-9)
    into = -np.einsum("ij,ij->i", normals_hand, motion) / length
    return np.asarray(into >= np.cos(np.radians(PRESS_ALIGN_DEG)))
