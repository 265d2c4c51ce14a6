"""Putting fingers on contacts: batched inverse kinematics and finger–object clearance.

A contact is usable only if the finger reaches it by IK with no link sinking into the object,
so every candidate contact of an evaluated hand pose is solved and checked at once; the ICR
then only ever picks contacts a finger can really take. Links are capsules sampled along their
axes and tested against the cloud's k-d tree. A link may lie against the surface — a wrapping
finger does — but not pass through it, neither where it ends nor on its closing sweep from
open; an unused finger is parked clear of the object. Nor may a link go below the plane the
object stands on (a knife lying on the table is held by fingertips just above it). During a
pick no link at all may touch the areas the pick forbids (A and E), as the judge counts any.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from nlmanip.stages.grasp import SupportPlane
from nlmanip.stages.hand import Finger, Hand

Array = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
#: How deep a link may seem to sink into the sampled surface before it collides [m]
#: (sampling leaves gaps, and a link lying on the surface is a contact, not a collision).
PENETRATION_M = 0.003
#: Around its own contact the fingertip touches the surface by design [m].
CONTACT_ZONE_M = 0.015
#: Samples along each link's axis (links are at most ~55 mm: under 6 mm apart).
LINK_SAMPLES = 10
#: A closing fingertip must move into the surface within this angle of the inward normal:
#: one that meets it edge-on (or moves away from it) slides round the object as it squeezes.
SLIP_COS = float(np.cos(np.radians(80)))
#: Step along the closing direction for the fingertip's motion, as a share of open→contact.
CLOSING_STEP = 0.02
#: Configurations checked between open and contact (the controller's joint-linear closing).
SWEEP_SAMPLES = 6
#: A pre-shaped fingertip waits this far out from its contact along the normal, or nearer
#: where that does not fit [m].
PRESHAPE_GAPS_M = (0.015, 0.01, 0.006)
#: Links keep this far above the support plane: unlike the sampled cloud, a table is solid
#: everywhere, and a fingertip pressed into it lifts the object off its contacts [m].
SUPPORT_CLEARANCE_M = 0.002
#: During a pick no link may come this near the areas the task forbids (A and E): the
#: judge counts any finger link pressing there, not just the planned fingertip. The cloud's
#: points are about 3 mm apart, so a link 2 mm from the nearest one may already touch the
#: surface between them, and the object shifts a little in the hand as the fingers squeeze [m].
KEEP_OFF_M = 0.005


def link_samples(finger: Finger, q: Array) -> tuple[Array, Array, BoolArray]:
    """Points (K, S, 3) along the finger's links for joint values q (K, n) in the hand frame,
    each sample's clearance radius (S,) and whether it lies on the last (distal) link (S,)."""
    frames = finger.chain(q)
    t = np.linspace(0.0, 1.0, LINK_SAMPLES)
    samples, radius, distal = [], [], []
    last = len(finger.joints) - 1
    for k, joint in enumerate(finger.joints):
        a, b = frames[k][:, :3, 3], frames[k + 1][:, :3, 3]
        samples.append(a[:, None, :] + t[None, :, None] * (b - a)[:, None, :])
        r = max(joint.link_radius_m, finger.tip_radius_m) if k == last else joint.link_radius_m
        radius.append(np.full(LINK_SAMPLES, r))
        distal.append(np.full(LINK_SAMPLES, k == last))
    return np.concatenate(samples, axis=1), np.concatenate(radius), np.concatenate(distal)


def clear(
    finger: Finger,
    q: Array,
    rotation: Array,
    origin: Array,
    tree: cKDTree,
    contacts_hand: Array | None = None,
    support: SupportPlane | None = None,
    keep_off: cKDTree | None = None,
) -> BoolArray:
    """Per configuration (K,): no link passes through the object (cloud in `tree`, object
    frame; the hand frame is `rotation`, `origin` in it) or below `support`. Near its own
    contact (K, 3) the distal link may touch the object. No link at all, the fingertip
    included, touches the points in `keep_off` (object frame)."""
    samples, radius, distal = link_samples(finger, q)
    k, s, _ = samples.shape
    limit = radius - PENETRATION_M
    local = samples.reshape(-1, 3) @ rotation.T + origin
    distance, _ = tree.query(local, distance_upper_bound=float(limit.max()))
    hit = distance.reshape(k, s) < limit[None, :]
    if contacts_hand is not None:
        near = np.linalg.norm(samples - contacts_hand[:, None, :], axis=2) < CONTACT_ZONE_M
        hit &= ~(near & distal[None, :])
    if support is not None:
        hit |= support.height_m(local).reshape(k, s) < radius[None, :] + SUPPORT_CLEARANCE_M
    if keep_off is not None:
        reach = radius + KEEP_OFF_M
        distance, _ = keep_off.query(local, distance_upper_bound=float(reach.max()))
        hit |= distance.reshape(k, s) < reach[None, :]
    return ~hit.any(axis=1)


def feasible(
    hand: Hand,
    finger: str,
    contacts_hand: Array,
    normals_hand: Array,
    rotation: Array,
    origin: Array,
    tree: cKDTree,
    close_into: BoolArray | None = None,
    sweep: bool = True,
    support: SupportPlane | None = None,
    keep_off: cKDTree | None = None,
) -> tuple[BoolArray, Array]:
    """Which contacts (N, 3) the finger can take, and the joint values (N, n) that do it;
    where `close_into` (N,) is set, only if the closing finger presses into the surface
    there (`closes_into`); with `sweep`, only if it gets there clear (`sweeps_clear`); none
    whose links end touching `keep_off` (see `clear`)."""
    f = hand.spec.finger(finger)
    if len(contacts_hand) == 0:
        return np.zeros(0, bool), np.zeros((0, len(f.actuated)))
    q, ok = hand.inverse_many(finger, contacts_hand + f.tip_radius_m * normals_hand)
    if close_into is not None:
        check = ok & close_into
        ok[check] = closes_into(f, q[check], normals_hand[check])
    ok[ok] = clear(f, q[ok], rotation, origin, tree, contacts_hand[ok], support, keep_off)
    if sweep:
        ok[ok] = sweeps_clear(f, q[ok], rotation, origin, tree, contacts_hand[ok], support)
    return ok, q


def sweeps_clear(
    finger: Finger,
    q: Array,
    rotation: Array,
    origin: Array,
    tree: cKDTree,
    contacts_hand: Array,
    support: SupportPlane | None = None,
) -> BoolArray:
    """Per configuration (K,): the finger closing from open to q — joint-linear, as the
    controller ramps it — passes no link through the object on its way there. One that
    strikes the object elsewhere first shoves and twists it before the others hold it, and
    the grasp that ends up holding it is on contacts nobody planned (a drill's fingers meant
    for the housing's back hit its grip, and it slid out of the hand in transport)."""
    ok = np.ones(len(q), bool)
    opened = finger.open_q()[None, :]
    for t in np.arange(1, SWEEP_SAMPLES) / SWEEP_SAMPLES:
        shape = opened + t * (q[ok] - opened)
        ok[ok] = clear(finger, shape, rotation, origin, tree, contacts_hand[ok], support)
    return ok


def preshape(
    hand: Hand,
    finger: str,
    q_contact: Array,
    contact_hand: Array,
    normal_hand: Array,
    rotation: Array,
    origin: Array,
    tree: cKDTree,
    support: SupportPlane | None = None,
) -> Array | None:
    """Joints that hold the fingertip out from its contact along the normal, clear of the
    object and the support, or None where the finger cannot wait there. Closing from it moves
    the tip straight into the surface; opened fully instead, fingers reaching down to a knife
    lying flat end in the table."""
    f = hand.spec.finger(finger)
    q_contact = np.asarray(q_contact, float)
    gaps = np.asarray(PRESHAPE_GAPS_M)
    targets = contact_hand + (f.tip_radius_m + gaps)[:, None] * normal_hand
    q, ok = hand.inverse_many(finger, targets, np.repeat(q_contact[None], len(targets), 0))
    if not ok.any():
        return None
    fits = clear(f, q[ok], rotation, origin, tree, support=support)
    return np.asarray(q[ok][int(np.argmax(fits))]) if fits.any() else None


def closes_into(finger: Finger, q: Array, normals_hand: Array) -> BoolArray:
    """Per configuration (K,): closing on from q — as the controller does, towards q past
    its open→q direction — moves the fingertip into the surface, not along it. A finger that
    meets the surface obliquely pushes the object sideways or slides off its contact."""
    step = CLOSING_STEP * (q - finger.open_q()[None, :])
    motion = finger.tip_centres(q + step) - finger.tip_centres(q)
    length = np.linalg.norm(motion, axis=1)
    moving = length > 1e-9
    into = np.zeros(len(q), bool)
    into[moving] = (
        -np.einsum("ij,ij->i", motion[moving], normals_hand[moving]) / length[moving] >= SLIP_COS
    )
    return into


def park(
    hand: Hand,
    finger: str,
    rotation: Array,
    origin: Array,
    tree: cKDTree,
    support: SupportPlane | None = None,
    keep_off: cKDTree | None = None,
) -> Array | None:
    """A configuration of an unused finger touching nothing: open, else curled, else straight."""
    f = hand.spec.finger(finger)
    lo, hi = f.limits()
    curled = np.where(np.arange(len(lo)) == 0, 0.0, hi) if len(lo) > 1 else hi
    options = np.stack([lo, curled, np.clip(np.zeros(len(lo)), lo, hi)])
    ok = clear(f, options, rotation, origin, tree, support=support, keep_off=keep_off)
    return options[int(np.argmax(ok))] if ok.any() else None
