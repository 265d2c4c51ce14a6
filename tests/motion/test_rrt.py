"""OMPL's RRTConnect behind `plan_path`: real planner, a wall to go round, seeded."""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable

import numpy as np
from nlmanip_motion_ompl.rrt import MAX_ITERATIONS, RRT_STATS, plan_path, straight_is_valid

LOWER, UPPER = -np.ones(3) * 2, np.ones(3) * 2


def valid(q: np.ndarray) -> bool:
    # a wall at x = 0 with a gap only where y > 1
    return not (abs(q[0]) < 0.2 and q[1] < 1.0)


def test_a_path_goes_round_the_wall_and_every_edge_is_valid() -> None:
    start, goal = np.array([-1.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0])
    assert not straight_is_valid(valid, start, goal)
    path = plan_path(valid, start, goal, LOWER, UPPER, seed=3, budget_s=2.0)
    assert path is not None
    assert np.allclose(path[0], start) and np.allclose(path[-1], goal)
    assert all(straight_is_valid(valid, a, b, 0.01) for a, b in itertools.pairwise(path))


def test_the_seed_reproduces_the_path() -> None:
    start, goal = np.array([-1.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0])
    a = plan_path(valid, start, goal, LOWER, UPPER, seed=7, budget_s=2.0)
    b = plan_path(valid, start, goal, LOWER, UPPER, seed=7, budget_s=2.0)
    assert a is not None and b is not None and np.array_equal(a, b)


def test_no_path_through_a_closed_wall() -> None:
    def closed(q: np.ndarray) -> bool:
        return abs(q[0]) >= 0.2

    path = plan_path(closed, np.array([-1.0, 0, 0]), np.array([1.0, 0, 0]), LOWER, UPPER, 1, 0.3)
    assert path is None


def test_a_query_without_a_path_stops_after_the_same_iterations_on_any_load() -> None:
    """The search is bounded by iterations, not wall time: a slow validity check (a loaded
    machine) checks the same states, and the wall-time cap is not what stopped it."""
    seen: list[list[float]] = [[], []]

    def closed(log: list[float], delay_s: float) -> Callable[[np.ndarray], bool]:
        def check(q: np.ndarray) -> bool:
            log.append(float(q.sum()))
            if delay_s:
                time.sleep(delay_s)
            return abs(q[0]) >= 0.2

        return check

    start, goal = np.array([-1.0, 0, 0]), np.array([1.0, 0, 0])
    before = RRT_STATS.capped
    for log, delay in zip(seen, (0.0, 2e-5), strict=True):
        assert plan_path(closed(log, delay), start, goal, LOWER, UPPER, 5, 600.0) is None
    assert seen[0] == seen[1] and len(seen[0]) > MAX_ITERATIONS
    assert RRT_STATS.capped == before


def test_a_query_the_wall_time_cap_stops_is_counted() -> None:
    def slow_closed(q: np.ndarray) -> bool:
        time.sleep(0.001)
        return abs(q[0]) >= 0.2

    before = RRT_STATS.capped
    start, goal = np.array([-1.0, 0, 0]), np.array([1.0, 0, 0])
    assert plan_path(slow_closed, start, goal, LOWER, UPPER, 1, 0.05) is None
    assert RRT_STATS.capped == before + 1


def test_the_shortest_path_repeats_with_its_seed_and_is_shorter() -> None:
    """A carried object's path is shortened further (the rope shortcut), deterministically:
    round the wall, seeds 2, 4 and 6 leave the random shortcuts 0.8-2.5 longer."""
    start, goal = np.array([-1.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0])

    def length(path: np.ndarray | None) -> float:
        assert path is not None
        return float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())

    for seed in (2, 4, 6):
        a = plan_path(valid, start, goal, LOWER, UPPER, seed, 2.0, shortest=True)
        b = plan_path(valid, start, goal, LOWER, UPPER, seed, 2.0, shortest=True)
        assert a is not None and b is not None and np.array_equal(a, b)
        assert all(straight_is_valid(valid, p, q, 0.01) for p, q in itertools.pairwise(a))
        assert length(a) < length(plan_path(valid, start, goal, LOWER, UPPER, seed, 2.0)) - 0.5
