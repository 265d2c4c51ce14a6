"""Time-parameterising joint paths: a trapezoidal speed profile along the path's length.

Length is measured as the largest joint displacement (the joint that moves most sets the
pace), so no joint exceeds `max_velocity` or `max_acceleration`; the path passes through its
waypoints without stopping, densified so the position controller tracks it closely.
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
) -> Trajectory:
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
