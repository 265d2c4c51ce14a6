"""Time-parameterising joint paths: a trapezoidal speed profile along the path's length.

Length is measured as the largest joint displacement (the joint that moves most sets the
pace), so no joint exceeds `max_velocity` or `max_acceleration`; the path passes through its
waypoints without stopping — or, carrying an object, only where it runs on about straight,
coming to rest at each corner (`CORNER_RAD`) — densified so the position controller tracks it
closely.
"""

from __future__ import annotations

from itertools import pairwise

import numpy as np
from numpy.typing import NDArray

from nlmanip.stages.motion import Trajectory

Array = NDArray[np.float64]
#: Well below the Panda's 2.1 rad/s: a held object must not be flung.
MAX_VELOCITY_RAD_S = 0.9
MAX_ACCELERATION_RAD_S2 = 2.0
#: A path carrying an object stops where it turns by more than this in joint space: taken at
#: cruise speed, a planner's corner reverses the hand in an instant, and a drill held by
#: friction was flung out at one. (An empty hand runs through: stopping there too changed
#: where marginal use grasps closed, and dropped the drill on 2 of 20 seeds.) [rad]
CORNER_RAD = np.radians(30.0)
#: Largest joint step between consecutive waypoints [rad].
DENSE_STEP_RAD = 0.02


def densify(waypoints: Array, step: float = DENSE_STEP_RAD) -> Array:
    out = [waypoints[0]]
    for a, b in pairwise(waypoints):
        n = max(1, int(np.ceil(np.abs(b - a).max() / step)))
        out.extend(a + (b - a) * t for t in np.linspace(0, 1, n + 1)[1:])
    return np.array(out)


def parameterise(
    waypoints: Array,
    max_velocity: float = MAX_VELOCITY_RAD_S,
    max_acceleration: float = MAX_ACCELERATION_RAD_S2,
    stop_at_corners: bool = False,
) -> Trajectory:
    """The path at full pace, through its corners or (`stop_at_corners`) resting at each."""
    points = np.atleast_2d(np.asarray(waypoints, float))
    if not stop_at_corners:
        return _rest_to_rest(points, max_velocity, max_acceleration)
    pieces = [
        _rest_to_rest(points[a : b + 1], max_velocity, max_acceleration)
        for a, b in pairwise(_corners(points))
    ]
    if not pieces:
        return _rest_to_rest(points, max_velocity, max_acceleration)
    q, times = [pieces[0].waypoints_rad], [pieces[0].times_s]
    for piece in pieces[1:]:
        q.append(piece.waypoints_rad[1:])
        times.append(piece.times_s[1:] + times[-1][-1])
    return Trajectory(np.concatenate(q), np.concatenate(times))


def _corners(points: Array) -> list[int]:
    """Indices of the path's ends and of the waypoints it turns more than `CORNER_RAD` at
    (waypoints it stands still at are skipped)."""
    moving = [0] + [
        i for i in range(1, len(points)) if np.abs(points[i] - points[i - 1]).max() > 1e-12
    ]
    if len(moving) < 2:
        return []
    keep = [moving[0]]
    for prev, here, nxt in zip(moving, moving[1:], moving[2:], strict=False):
        a, b = points[here] - points[prev], points[nxt] - points[here]
        cos = float(a @ b / (np.linalg.norm(a) * np.linalg.norm(b)))
        if cos < np.cos(CORNER_RAD):
            keep.append(here)
    keep.append(moving[-1])
    return keep


def _rest_to_rest(waypoints: Array, max_velocity: float, max_acceleration: float) -> Trajectory:
    q = densify(np.atleast_2d(np.asarray(waypoints, float)))
    if len(q) == 1:
        return Trajectory(q, np.zeros(1))
    s = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(q, axis=0)).max(axis=1))])
    total = float(s[-1])
    if total < 1e-9:
        return Trajectory(q[:1], np.zeros(1))
    ramp = max_velocity**2 / max_acceleration  # distance to reach full speed and stop again
    if total >= ramp:
        t_acc = max_velocity / max_acceleration
        cruise = (total - ramp) / max_velocity
        times = np.array([_trapezoid(x, total, max_velocity, t_acc, cruise) for x in s])
    else:  # never reaches full speed: a triangle
        peak = np.sqrt(total * max_acceleration)
        t_acc = peak / max_acceleration
        times = np.array([_trapezoid(x, total, peak, t_acc, 0.0) for x in s])
    return Trajectory(q, times)


def _trapezoid(x: float, total: float, v: float, t_acc: float, cruise: float) -> float:
    a = v / t_acc
    d_acc = 0.5 * a * t_acc**2
    if x <= d_acc:
        return float(np.sqrt(2 * x / a))
    if x <= total - d_acc:
        return t_acc + (x - d_acc) / v
    left = max(total - x, 0.0)
    return 2 * t_acc + cruise - float(np.sqrt(2 * left / a))
