"""Hands as serial fingers on a palm: kinematics, workspaces and the component interface.

Frames: the *hand frame* has its origin at the palm's centre on the palm surface, +z out of the
palm (the approach direction, towards the object), +x from the wrist towards the fingers' side,
and the arm flange behind the palm at `flange_offset_m` along −z. Every finger is a chain of
joints from its base (a pose in the hand frame); its contact surface is a fingertip sphere of
`tip_radius_m` whose centre is the chain's end. A joint may be coupled to an earlier one
(DLR/HIT II's distal joint follows the middle one 1:1): couplings are kinematic here, and the
simulator's controller must enforce them (pybullet ignores URDF `mimic`).

`Hand` is the registry kind `hand`; the built-in models live in `plugins/nlmanip_hands`.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Joint:
    """One joint: `kind` revolute (about `axis`, radians) or prismatic (along `axis`, metres),
    then a rigid `offset_m` to the next joint along the link. `coupled_to` names an earlier
    joint of the same finger whose value this one copies times `ratio`."""

    name: str
    kind: str
    axis: tuple[float, float, float]
    offset_m: tuple[float, float, float]
    lower: float
    upper: float
    coupled_to: str | None = None
    ratio: float = 1.0
    link_radius_m: float = 0.009
    max_effort: float = 0.5


@dataclass(frozen=True)
class Finger:
    """A serial finger: base pose in the hand frame, its joints, its fingertip sphere.

    `closing_hand` is the direction (hand frame) the fingertip pushes in as the finger closes:
    a contact is usable when the force into the surface has a component along it.
    `pad_half_m` > 0 makes the tip a flat pad facing `closing_hand` (a gripper's jaw), of those
    half extents along `pad_axes`: the contact may then lie anywhere on the pad, and
    `tip_radius_m` is half the pad's thickness.
    """

    name: str
    base_position_m: tuple[float, float, float]
    base_rpy_rad: tuple[float, float, float]
    joints: tuple[Joint, ...]
    tip_radius_m: float = 0.01
    closing_hand: tuple[float, float, float] = (0.0, 0.0, 1.0)
    pad_half_m: tuple[float, float] = (0.0, 0.0)

    @property
    def has_pad(self) -> bool:
        return self.pad_half_m[0] > 0 or self.pad_half_m[1] > 0

    @cached_property
    def pad_axes(self) -> Array:
        """Two unit vectors (2, 3) spanning the pad's plane, orthogonal to `closing_hand`."""
        c = np.asarray(self.closing_hand, float)
        helper = np.array([0.0, 0.0, 1.0]) if abs(c[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
        u = np.cross(c, helper)
        u /= np.linalg.norm(u)
        return np.stack([u, np.cross(c, u)])

    @cached_property
    def actuated(self) -> tuple[Joint, ...]:
        return tuple(j for j in self.joints if j.coupled_to is None)

    def full_q(self, q_actuated: Array) -> Array:
        """All joint values (N, n_joints) from the actuated ones (N, n_actuated)."""
        q = np.atleast_2d(np.asarray(q_actuated, float))
        index = {j.name: i for i, j in enumerate(self.actuated)}
        values: dict[str, Array] = {}
        for j in self.joints:
            if j.coupled_to is None:
                values[j.name] = q[:, index[j.name]]
            else:
                values[j.name] = j.ratio * values[j.coupled_to]
        return np.stack([values[j.name] for j in self.joints], axis=1)

    @cached_property
    def base_matrix(self) -> Array:
        return _transform(_rpy(self.base_rpy_rad), np.asarray(self.base_position_m))

    def chain(self, q_actuated: Array) -> list[Array]:
        """Transforms (N, 4, 4) of the base, of each joint's child frame and of the tip."""
        rotations, positions = self._walk(q_actuated)
        frames = []
        for r, p in zip(rotations, positions, strict=True):
            m = np.zeros((len(p), 4, 4))
            m[:, :3, :3], m[:, :3, 3], m[:, 3, 3] = r, p, 1.0
            frames.append(m)
        return frames

    def tip_centres(self, q_actuated: Array) -> Array:
        """Fingertip sphere centres (N, 3) in the hand frame."""
        return self._walk(q_actuated)[1][-1]

    def _walk(self, q_actuated: Array) -> tuple[list[Array], list[Array]]:
        """Rotations (N, 3, 3) and origins (N, 3) of the base, each joint's frame, the tip:
        3×3 rotations by Rodrigues' formula, the hot loop of IK and workspace sampling."""
        q = self.full_q(q_actuated)
        n = len(q)
        r = np.broadcast_to(self.base_matrix[:3, :3], (n, 3, 3))
        p = np.broadcast_to(self.base_matrix[:3, 3], (n, 3))
        rotations, positions = [r], [p]
        for k, (j, (axis, kx, kk, offset)) in enumerate(
            zip(self.joints, self._geometry, strict=True)
        ):
            if j.kind == "revolute":
                local = (
                    np.eye(3)
                    + np.sin(q[:, k])[:, None, None] * kx
                    + (1 - np.cos(q[:, k]))[:, None, None] * kk
                )
                r = r @ local
            else:
                p = p + (r @ axis) * q[:, k][:, None]
            p = p + r @ offset
            rotations.append(r)
            positions.append(p)
        return rotations, positions

    @cached_property
    def _geometry(self) -> tuple[tuple[Array, Array, Array, Array], ...]:
        """Per joint: axis, Rodrigues' K and K², offset — built once, not on every FK pass."""
        out = []
        for j in self.joints:
            axis = np.asarray(j.axis, float)
            kx, kk = _skew_terms(axis)
            out.append((axis, kx, kk, np.asarray(j.offset_m, float)))
        return tuple(out)

    def press_capacity_n(self, q_actuated: Array, direction_hand: Array) -> float:
        """The largest force [N] the fingertip at joints `q_actuated` can push with along
        `direction_hand` (a unit vector, hand frame) before a joint's motor gives way: the
        least of each revolute joint's `max_effort` over the torque a newton there asks of
        it (inf where no joint is loaded). A finger reaching out straight presses less than
        one curled round: the same motors act through a longer lever."""
        rotations, positions = self._walk(np.asarray(q_actuated, float)[None])
        tip = positions[-1][0]
        push = np.asarray(direction_hand, float)
        capacity = float("inf")
        for k, joint in enumerate(self.joints):
            if joint.kind != "revolute":
                continue
            axis = rotations[k][0] @ np.asarray(joint.axis, float)
            torque = abs(float(axis @ np.cross(tip - positions[k][0], push)))
            if torque > 1e-9:
                capacity = min(capacity, joint.max_effort / torque)
        return capacity

    def open_q(self) -> Array:
        """Actuated joints of the open finger: each joint at the limit (or zero, when inside
        the limits and no worse) that moves the tip back against its closing direction."""
        return self._open_q.copy()

    def let_go_q(self, q_actuated: Array) -> Array:
        """Actuated joints of the finger opened from `q_actuated` without moving sideways:
        every joint that moves the tip along its closing direction to its open value, a
        sideways one (a spread) left where it is. Swinging a spread back to centre as the
        hand lets go sweeps the finger across the object it has just set down (a ring finger
        spread 0.26 rad pushed a spray 12 N sideways, turned it 48° and tipped it)."""
        q = np.asarray(q_actuated, float).copy()
        q[~self._sideways] = self._open_q[~self._sideways]
        return q

    @cached_property
    def _open_q(self) -> Array:
        return self._opening[0]

    @cached_property
    def _sideways(self) -> NDArray[np.bool_]:
        return self._opening[1]

    @cached_property
    def _opening(self) -> tuple[Array, NDArray[np.bool_]]:
        """The open configuration and which joints move the tip only sideways: worked out
        once per finger, as the grasp planner asks for it hundreds of times a plan."""
        lo, hi = self.limits()
        closing = np.asarray(self.closing_hand, float)
        q = np.clip(np.zeros(len(lo)), lo, hi)
        sideways = np.zeros(len(lo), bool)
        for k in range(len(lo)):
            options = [lo[k], q[k], hi[k]]
            depth = []
            for v in options:
                trial = q.copy()
                trial[k] = v
                depth.append(float(self.tip_centres(trial)[0] @ closing))
            # ties (a sideways joint) keep the centred value
            sideways[k] = len({round(d, 4) for d in depth}) == 1
            best = min(range(3), key=lambda i: (round(depth[i], 4), i != 1))
            q[k] = options[best]
        return q, sideways

    def limits(self) -> tuple[Array, Array]:
        return (
            np.array([j.lower for j in self.actuated]),
            np.array([j.upper for j in self.actuated]),
        )


@dataclass(frozen=True)
class HandModel:
    """A whole hand: palm box, fingers, which finger presses triggers, how it mounts, and
    `pad_radius_m` > 0 for flat contact pads (a gripper's jaws) rather than fingertip points."""

    name: str
    fingers: tuple[Finger, ...]
    palm_size_m: tuple[float, float, float]
    trigger_finger: str
    pad_radius_m: float = 0.0
    flange_offset_m: float = 0.03
    palm_mass_kg: float = 0.5
    notes: str = ""

    def finger(self, name: str) -> Finger:
        return next(f for f in self.fingers if f.name == name)

    def let_go(self, hand_q: Mapping[str, tuple[float, ...]]) -> dict[str, tuple[float, ...]]:
        """The hand opened from `hand_q` (actuated joints per finger) to let go of what it
        holds, each finger as `Finger.let_go_q` opens it; a finger `hand_q` lacks opens fully."""
        opened = {
            f.name: f.let_go_q(np.asarray(hand_q[f.name])) if f.name in hand_q else f.open_q()
            for f in self.fingers
        }
        return {name: tuple(float(v) for v in q) for name, q in opened.items()}


@dataclass(frozen=True)
class Workspace:
    """Sampled reach of one finger: tip sphere centres (N, 3) [m] in the hand frame and the
    actuated joint values (N, n_actuated) that put them there."""

    finger: str
    tip_centres: Array = field(repr=False)
    q: Array = field(repr=False)


class Hand(ABC):
    """A hand component: its kinematic `model()`; workspaces and IK derive from it.

    Implementations only describe the hand; `workspace` and `inverse` have defaults that work
    for any serial-finger model (dense sampling of the joint space, damped least squares
    started from the nearest sample).
    """

    @abstractmethod
    def model(self) -> HandModel:
        """The hand's geometry and kinematics."""

    @cached_property
    def spec(self) -> HandModel:
        """`model()`, built once."""
        return self.model()

    @cached_property
    def _workspaces(self) -> dict[str, tuple[Workspace, cKDTree]]:
        return {}

    def workspace(self, finger: str) -> Workspace:
        """The finger's sampled reach, computed once per hand: dense enough that neighbouring
        tip centres lie a few millimetres apart (wide joints get more samples)."""
        return self._sampled(finger)[0]

    def _sampled(self, finger: str) -> tuple[Workspace, cKDTree]:
        if finger not in self._workspaces:
            f = self.spec.finger(finger)
            lo, hi = f.limits()
            counts = [
                200 if len(lo) == 1 else 48 if b - a > 0.6 else 9
                for a, b in zip(lo, hi, strict=True)
            ]
            axes = [np.linspace(a, b, n) for a, b, n in zip(lo, hi, counts, strict=True)]
            q = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, len(axes))
            tips = f.tip_centres(q)
            if f.has_pad:  # every point of the pad face can touch
                a, b = f.pad_half_m
                grid = np.stack(
                    np.meshgrid(np.linspace(-a, a, 7), np.linspace(-b, b, 7)), -1
                ).reshape(-1, 2)
                offsets = grid @ f.pad_axes
                tips = (tips[:, None, :] + offsets[None]).reshape(-1, 3)
                q = np.repeat(q, len(offsets), axis=0)
            self._workspaces[finger] = (Workspace(finger, tips, q), cKDTree(tips))
        return self._workspaces[finger]

    def inverse(
        self, finger: str, tip_centre_hand: Array, start: Array | None = None
    ) -> Array | None:
        """Actuated joint values putting the fingertip centre at `tip_centre_hand` (within
        1.5 mm, inside the limits), or None: damped least squares from `start` (default: the
        nearest workspace sample)."""
        target = np.asarray(tip_centre_hand, float)[None, :]
        starts = None if start is None else np.asarray(start, float)[None, :]
        q, ok = self.inverse_many(finger, target, starts)
        return q[0] if ok[0] else None

    def inverse_many(
        self, finger: str, targets_hand: Array, starts: Array | None = None
    ) -> tuple[Array, NDArray[np.bool_]]:
        """Batched `inverse`: joint values (N, n) for tip-centre targets (N, 3) from starts
        (N, n; default the nearest workspace samples), and which reach within 1.5 mm."""
        f = self.spec.finger(finger)
        lo, hi = f.limits()
        targets = np.asarray(targets_hand, float)
        if starts is None:
            ws, tree = self._sampled(finger)
            starts = ws.q[tree.query(targets)[1]]
        q = np.asarray(starts, float).copy()
        dof = q.shape[1]
        h = 1e-5
        probe_offsets = np.vstack([np.zeros(dof), h * np.eye(dof)])  # (1 + dof, dof)
        active = np.arange(len(q))
        # starts lie millimetres from their targets: a few steps converge, more are wasted
        # on targets the finger cannot reach
        for _ in range(8):
            # the tip and finite-difference Jacobian of every unsolved target in one FK pass
            qa = q[active]
            tips = f.tip_centres((qa[:, None, :] + probe_offsets[None]).reshape(-1, dof))
            tips = tips.reshape(len(qa), dof + 1, 3)
            err = targets[active] - tips[:, 0]
            unsolved = np.linalg.norm(err, axis=1) >= 2e-4
            active, qa, tips, err = active[unsolved], qa[unsolved], tips[unsolved], err[unsolved]
            if len(active) == 0:
                break
            jac = np.transpose((tips[:, 1:] - tips[:, :1]) / h, (0, 2, 1))  # (n, 3, dof)
            jac_t = np.transpose(jac, (0, 2, 1))
            step = jac_t @ np.linalg.solve(jac @ jac_t + 1e-6 * np.eye(3), err[:, :, None])
            q[active] = np.clip(qa + step[:, :, 0], lo, hi)
        if f.has_pad:
            return self._inverse_pad(f, targets, q)
        ok = np.linalg.norm(targets - f.tip_centres(q), axis=1) <= 1.5e-3
        return q, ok

    def _inverse_pad(self, f: Finger, targets: Array, q: Array) -> tuple[Array, NDArray[np.bool_]]:
        """A pad needs only its face at the target's depth along the closing direction, with
        the target inside the pad: damped least squares on that one residual."""
        lo, hi = f.limits()
        closing = np.asarray(f.closing_hand, float)
        dof = q.shape[1]
        h = 1e-5
        probe_offsets = np.vstack([np.zeros(dof), h * np.eye(dof)])
        for _ in range(8):
            tips = f.tip_centres((q[:, None, :] + probe_offsets[None]).reshape(-1, dof))
            tips = tips.reshape(len(q), dof + 1, 3)
            residual = (targets - tips[:, 0]) @ closing  # (n,)
            if np.all(np.abs(residual) < 2e-4):
                break
            jac = ((tips[:, 1:] - tips[:, :1]) / h) @ closing  # (n, dof)
            step = jac * (residual / ((jac * jac).sum(axis=1) + 1e-6))[:, None]
            q = np.clip(q + step, lo, hi)
        err = targets - f.tip_centres(q)
        in_pad = np.all(np.abs(err @ f.pad_axes.T) <= np.asarray(f.pad_half_m) + 1e-9, axis=1)
        return q, in_pad & (np.abs(err @ closing) <= 1.5e-3)


def _rpy(rpy: tuple[float, float, float]) -> Array:
    r, p, y = rpy
    rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
    ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
    rz = np.array([[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]])
    return rz @ ry @ rx


def _transform(r: Array, t: Array) -> Array:
    m = np.eye(4)
    m[:3, :3] = r
    m[:3, 3] = t
    return m


def _skew_terms(axis: Array) -> tuple[Array, Array]:
    """K and K² of `axis`'s cross-product matrix (Rodrigues: R = I + sin K + (1 − cos) K²)."""
    k = axis / np.linalg.norm(axis)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return kx, kx @ kx
