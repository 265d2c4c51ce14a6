"""Straight hand motions as pose arithmetic: shifting a hand pose in the world or along its
own axes, and interpolating between two (the phases' approach, lift, place and retreat lines
are these poses, each solved by IK)."""

from __future__ import annotations

import math

import numpy as np

from nlmanip.geometry import Pose, quaternion_from_matrix, rotation_matrix


def shift(pose: Pose, delta: tuple[float, ...]) -> Pose:
    """`pose` moved by `delta` in the world."""
    p = np.add(pose.position, delta)
    return Pose((float(p[0]), float(p[1]), float(p[2])), pose.orientation)


def shift_local(pose: Pose, delta: tuple[float, ...]) -> Pose:
    """`pose` moved by `delta` along its own axes."""
    return pose.compose(Pose((float(delta[0]), float(delta[1]), float(delta[2]))))


def interpolate(a: Pose, b: Pose, t: float) -> Pose:
    """The pose a share `t` of the way from `a` to `b`: position linear, orientation slerped
    about the one axis that turns `a` into `b`."""
    p = (1 - t) * np.asarray(a.position) + t * np.asarray(b.position)
    ra, rb = rotation_matrix(a.orientation), rotation_matrix(b.orientation)
    rel = ra.T @ rb
    angle = math.acos(max(-1.0, min(1.0, (np.trace(rel) - 1) / 2)))
    if angle < 1e-9:
        r = ra
    else:
        axis = np.array([rel[2, 1] - rel[1, 2], rel[0, 2] - rel[2, 0], rel[1, 0] - rel[0, 1]])
        axis /= max(np.linalg.norm(axis), 1e-12)
        k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        th = t * angle
        r = ra @ (np.eye(3) + math.sin(th) * k + (1 - math.cos(th)) * (k @ k))
    return Pose((float(p[0]), float(p[1]), float(p[2])), quaternion_from_matrix(r))
