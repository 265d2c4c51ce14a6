"""Stage `regions`: reachable points R per finger, and the task's graspable sets (§4.2).

    G1 = (R ∩ F) − (A ∪ E)          pick and place: touch only free area
    G2 = (R ∩ (F ∪ A)) − E          tool and device use: keep the environment area free

and for a device, the hand's trigger finger must be on A. Reachability comes from each finger's
sampled workspace as a voxel occupancy grid in the hand frame (built once per hand, cached), so
testing thousands of cloud points for a hand pose is an array lookup.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from nlmanip.objectdb.ply import LABEL_A, LABEL_E, LABEL_F
from nlmanip.stages.hand import Hand

Array = NDArray[np.float64]
#: Reachability grid resolution [m].
VOXEL_M = 0.005
#: Tip centres must stay in front of the palm by this much [m].
PALM_CLEARANCE_M = 0.002
#: A contact's push must lean at most 70° away from the finger's closing direction.
CLOSING_COS = float(np.cos(np.radians(70)))
PRESS_COS = float(np.cos(np.radians(45)))
#: F points this close to A are the body A sticks out of [m].
PRESS_NEIGHBOURHOOD_M = 0.05


@dataclass(frozen=True)
class ReachGrid:
    """Every finger's reachable tip-centre volume as one voxel grid in the hand frame: bit k of
    a cell is set when finger k's tip centre can be there (one lookup serves all fingers)."""

    origin: Array
    bits: NDArray[np.uint32]

    def lookup(self, points_hand: Array) -> NDArray[np.uint32]:
        """The finger bits of the cells holding `points_hand` (0 outside the grid)."""
        idx = np.floor((points_hand - self.origin) / VOXEL_M).astype(np.int64)
        shape = np.array(self.bits.shape)
        inside = np.all((idx >= 0) & (idx < shape), axis=1)
        out = np.zeros(len(points_hand), np.uint32)
        i = idx[inside]
        out[inside] = self.bits[i[:, 0], i[:, 1], i[:, 2]]
        return out

    def contains(self, finger_index: int, points_hand: Array) -> NDArray[np.bool_]:
        return (self.lookup(points_hand) >> np.uint32(finger_index)) & np.uint32(1) == 1


def build_grid(tips_per_finger: list[Array]) -> ReachGrid:
    every = np.vstack(tips_per_finger)
    origin = every.min(axis=0) - 2 * VOXEL_M
    shape = np.ceil((every.max(axis=0) - origin) / VOXEL_M).astype(int) + 3
    bits = np.zeros(tuple(shape), np.uint32)
    for k, tips in enumerate(tips_per_finger):
        idx = np.floor((tips - origin) / VOXEL_M).astype(int)
        bits[idx[:, 0], idx[:, 1], idx[:, 2]] |= np.uint32(1 << k)
    return ReachGrid(origin, bits)


@lru_cache(maxsize=16)
def _grid(hand: Hand) -> ReachGrid:
    return build_grid([_dense_tips(hand, f.name) for f in hand.spec.fingers])


def _dense_tips(hand: Hand, finger: str) -> Array:
    # the workspace samples lie closer than a voxel apart: the grid needs no dilation, which
    # would call points reachable that the fingertip cannot touch
    f = hand.spec.finger(finger)
    tips = hand.workspace(finger).tip_centres
    return tips[tips[:, 2] > f.tip_radius_m + PALM_CLEARANCE_M]


def reach_grid(hand: Hand) -> ReachGrid:
    """The reachability grid of all fingers of `hand` (computed once per hand instance)."""
    return _grid(hand)


def reachable_mask(hand: Hand, points_hand: Array, normals_hand: Array) -> NDArray[np.bool_]:
    """R as a mask (N, fingers): which points each fingertip sphere can touch from outside.

    A point counts when the fingertip's centre, one tip radius out along the surface normal,
    lies in the finger's workspace and the finger, closing, would press into the surface there
    (the push −n has a component of at least cos 70° along the finger's closing direction): a
    thumb cannot press on the far side of what it holds.
    """
    fingers = hand.spec.fingers
    grid = reach_grid(hand)
    closing = np.array([f.closing_hand for f in fingers], float).T
    out = (-normals_hand @ closing) >= CLOSING_COS
    bits_by_radius: dict[float, NDArray[np.uint32]] = {}
    for k, f in enumerate(fingers):
        if f.tip_radius_m not in bits_by_radius:
            bits_by_radius[f.tip_radius_m] = grid.lookup(
                points_hand + f.tip_radius_m * normals_hand
            )
        out[:, k] &= (bits_by_radius[f.tip_radius_m] >> np.uint32(k)) & np.uint32(1) == 1
    return out


def reachable(hand: Hand, points_hand: Array, normals_hand: Array) -> dict[str, NDArray[np.int64]]:
    """R: per finger, indices of the points it can touch (`reachable_mask`)."""
    mask = reachable_mask(hand, points_hand, normals_hand)
    return {f.name: np.flatnonzero(mask[:, k]) for k, f in enumerate(hand.spec.fingers)}


def allowed_mask(
    labels: NDArray[np.uint8],
    task: str,
    kind: str,
    fingers: tuple[str, ...],
    trigger_finger: str,
    normals: Array | None = None,
    points: Array | None = None,
) -> NDArray[np.bool_]:
    """Per point and finger (N, fingers), whether the task lets that finger touch it: F for a
    pick (G1), F or A for a use (G2), and for a device's use A for the trigger finger, F for
    the rest (the trigger finger presses the trigger, the others hold the body). Given the
    `normals` and `points`, the trigger finger gets only the A points on the face a press goes
    into."""
    column = labels == LABEL_F if task == "pick" else labels != LABEL_E
    out = np.repeat(column[:, None], len(fingers), axis=1)
    if task == "use" and kind == "device":
        trigger = labels == LABEL_A
        if normals is not None and points is not None:
            trigger &= press_face(labels, normals, points)
        for k, finger in enumerate(fingers):
            out[:, k] = trigger if finger == trigger_finger else (labels == LABEL_F)
    return out


def press_face(labels: NDArray[np.uint8], normals: Array, points: Array) -> NDArray[np.bool_]:
    """The A points on the face a press goes into (`_press_face`), worked out once per cloud:
    a device's use grasp asks for them at every hand pose it refines."""
    key = hashlib.blake2b(labels.tobytes() + normals.tobytes() + points.tobytes()).digest()
    cached = _PRESS_FACES.get(key)
    if cached is None:
        cached = _press_face(labels, normals, points)
        cached.setflags(write=False)
        if len(_PRESS_FACES) >= 32:
            _PRESS_FACES.pop(next(iter(_PRESS_FACES)))
        _PRESS_FACES[key] = cached
    return cached


_PRESS_FACES: dict[bytes, NDArray[np.bool_]] = {}


def _press_face(labels: NDArray[np.uint8], normals: Array, points: Array) -> NDArray[np.bool_]:
    """The A points on the face a press goes into: those facing (within 45°) the way A sticks
    out of the F body around it — a trigger's front, not its sides, bottom or back.

    The direction comes from the F points near A, not from A's own normals: a box-shaped
    trigger's face normals cancel out, leaving whichever face has no opposite (the bottom)."""
    a = labels == LABEL_A
    f = labels == LABEL_F
    if not a.any() or not f.any():
        return a
    distance, _ = cKDTree(points[a]).query(points[f], distance_upper_bound=PRESS_NEIGHBOURHOOD_M)
    body = points[f][np.isfinite(distance)]
    if len(body) == 0:
        return a
    out = points[a].mean(axis=0) - body.mean(axis=0)
    norm = float(np.linalg.norm(out))
    if norm < 1e-9:
        return a
    return a & (normals @ (out / norm) >= PRESS_COS)


def graspable(
    reach: dict[str, NDArray[np.int64]],
    labels: NDArray[np.uint8],
    task: str,
    kind: str,
    trigger_finger: str,
    normals: Array | None = None,
) -> dict[str, NDArray[np.int64]]:
    """G1 / G2 per finger from R per finger (see `allowed_mask`)."""
    fingers = tuple(reach)
    allowed = allowed_mask(labels, task, kind, fingers, trigger_finger, normals)
    return {f: idx[allowed[idx, k]] for k, (f, idx) in enumerate(reach.items())}


def near_forbidden(
    points: Array, labels: NDArray[np.uint8], task: str, margin_m: float
) -> NDArray[np.bool_]:
    """Allowed points closer than `margin_m` to a forbidden one: a fingertip sphere of that
    radius touching there also touches the forbidden area wherever the surface turns, and
    the contact creeps towards it as the grip settles."""
    bad = forbidden(labels, task)
    if not bad.any() or bad.all():
        return np.zeros(len(labels), bool)
    distance, _ = cKDTree(points[bad]).query(points, distance_upper_bound=margin_m)
    return ~bad & np.isfinite(distance)


def forbidden(labels: NDArray[np.uint8], task: str) -> NDArray[np.bool_]:
    """Points a contact must never touch for the task: E always, A during a pick (CONTRACT)."""
    bad = labels == LABEL_E
    if task == "pick":
        bad |= labels == LABEL_A
    return bad
