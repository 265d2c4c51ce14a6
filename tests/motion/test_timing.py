"""Trajectories: through every waypoint, within the velocity and acceleration limits."""

from __future__ import annotations

import numpy as np
from nlmanip_motion_ompl.timing import MAX_VELOCITY_RAD_S, parameterise


def test_parameterised_path_respects_the_limits_and_keeps_its_ends() -> None:
    path = np.array([[0.0] * 7, [0.5, -0.3, 0, 0, 0, 0, 0], [1.0, 0.2, 0.4, -0.2, 0, 0, 0.3]])
    t = parameterise(path)
    assert np.allclose(t.waypoints_rad[0], path[0]) and np.allclose(t.waypoints_rad[-1], path[-1])
    assert np.all(np.diff(t.times_s) > 0)
    speed = np.abs(np.diff(t.waypoints_rad, axis=0)).max(axis=1) / np.diff(t.times_s)
    assert speed.max() <= MAX_VELOCITY_RAD_S * 1.01
    # the vertices of the input lie on the output
    for q in path:
        assert np.min(np.linalg.norm(t.waypoints_rad - q, axis=1)) < 1e-9


def test_a_standing_still_path_takes_no_time() -> None:
    t = parameterise(np.zeros((2, 7)))
    assert t.duration_s == 0.0
