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


def test_a_carrying_path_comes_to_rest_at_a_sharp_corner_and_runs_on_through_a_gentle_one() -> None:
    # out along joint 0, then back along joint 1: a planner's via point turning the hand 90°
    path = np.array([[0.0] * 7, [0.6, 0, 0, 0, 0, 0, 0], [0.6, 0.6, 0, 0, 0, 0, 0]])
    t = parameterise(path, stop_at_corners=True)
    corner = int(np.argmin(np.linalg.norm(t.waypoints_rad - path[1], axis=1)))
    speed = np.abs(np.diff(t.waypoints_rad, axis=0)).max(axis=1) / np.diff(t.times_s)
    assert speed[corner - 1] < 0.25 * speed.max() and speed[corner] < 0.25 * speed.max()
    # about straight on (10°): no stop
    bend = np.array([[0.0] * 7, [0.6, 0, 0, 0, 0, 0, 0], [1.2, 0.1, 0, 0, 0, 0, 0]])
    t = parameterise(bend, stop_at_corners=True)
    middle = int(np.argmin(np.linalg.norm(t.waypoints_rad - bend[1], axis=1)))
    speed = np.abs(np.diff(t.waypoints_rad, axis=0)).max(axis=1) / np.diff(t.times_s)
    assert speed[middle] > 0.9 * speed.max()


def test_an_empty_hand_runs_through_its_corners() -> None:
    path = np.array([[0.0] * 7, [0.6, 0, 0, 0, 0, 0, 0], [0.6, 0.6, 0, 0, 0, 0, 0]])
    t = parameterise(path)
    corner = int(np.argmin(np.linalg.norm(t.waypoints_rad - path[1], axis=1)))
    speed = np.abs(np.diff(t.waypoints_rad, axis=0)).max(axis=1) / np.diff(t.times_s)
    assert speed[corner] > 0.9 * speed.max()
