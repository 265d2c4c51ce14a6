"""OMPL's RRTConnect behind a plain function: joint-space paths between two configurations.

OMPL's conventions (camelCase, its global RNG, its logging) stay in this module. The RNG is
seeded before every query, and both the search and the simplification are bounded by
iterations, not wall time, so a seed reproduces a path exactly on a busy machine too (two
bench workers sharing two cores, a loaded CI runner). The wall-time budget stays as a safety
cap only: a query stopped by it is counted in `RRT_STATS.capped`, because its outcome then
depends on the machine. The caller passes a plain `is_valid(q)` callable.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
#: Collision checks along an edge every this many radians of joint-space distance.
CHECK_RESOLUTION_RAD = 0.04
SIMPLIFY_STEPS = 60
#: RRTConnect iterations per query: about 2.2 s of search on one quiet core of the 2-core
#: reference machine (450 iterations/s on the tabletop), where a 2 s wall-time budget bounded
#: it before — the search gives up about where it gave up, but at the same iteration every
#: time, however loaded the machine.
MAX_ITERATIONS = 1000


@dataclass
class RrtStats:
    """This process's RRT queries so far: how many ran and how many the wall-time cap (not
    the iteration bound) stopped — those are the queries a faster machine may answer."""

    queries: int = 0
    capped: int = 0


RRT_STATS = RrtStats()


def plan_path(
    is_valid: Callable[[Array], bool],
    start: Array,
    goal: Array,
    lower: Array,
    upper: Array,
    seed: int,
    budget_s: float,
    shortest: bool = False,
) -> Array | None:
    """Waypoints (N, n) from `start` to `goal`, simplified, or None if none was found;
    `shortest`, shortened further by OMPL's rope shortcut."""
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    ou.RNG.setSeed(max(1, int(seed)))
    n = len(start)
    space = ob.RealVectorStateSpace(n)
    bounds = ob.RealVectorBounds(n)
    for i in range(n):
        bounds.setLow(i, float(lower[i]))
        bounds.setHigh(i, float(upper[i]))
    space.setBounds(bounds)
    setup = og.SimpleSetup(space)

    def check(state: object) -> bool:
        return bool(is_valid(np.array([state[i] for i in range(n)])))  # type: ignore[index]

    setup.setStateValidityChecker(check)
    info = setup.getSpaceInformation()
    info.setStateValidityCheckingResolution(CHECK_RESOLUTION_RAD / space.getMaximumExtent())
    a, b = space.allocState(), space.allocState()
    for i in range(n):
        a[i], b[i] = float(start[i]), float(goal[i])
    setup.setStartAndGoalStates(a, b)
    setup.setPlanner(og.RRTConnect(info))
    iterations = [0]

    def exhausted() -> bool:
        iterations[0] += 1
        return iterations[0] > MAX_ITERATIONS

    timed = ob.timedPlannerTerminationCondition(budget_s)
    status = setup.solve(
        ob.plannerOrTerminationCondition(ob.PlannerTerminationCondition(exhausted), timed)
    )
    RRT_STATS.queries += 1
    found = setup.haveExactSolutionPath()
    if not found and iterations[0] <= MAX_ITERATIONS:
        RRT_STATS.capped += 1
    if not found:
        del status
        return None
    path = setup.getSolutionPath()
    simplifier = og.PathSimplifier(info)
    simplifier.reduceVertices(path, SIMPLIFY_STEPS)
    simplifier.partialShortcutPath(path, SIMPLIFY_STEPS)
    simplifier.collapseCloseVertices(path, SIMPLIFY_STEPS)
    if shortest:
        # each waypoint joined to the farthest one it sees, without random draws (a seed
        # still repeats the path): the random shortcuts left a held drill's transport 15.7
        # rad round the joints where this makes it 9.2, and held by friction it fell out on
        # the longer one. Empty-handed paths stay as they were: shortened, they changed how
        # the arm arrives at a grasp, and the drill's marginal use grasps dropped it
        simplifier.ropeShortcutPath(path)
    states = path.getStates()
    return np.array([[s[i] for i in range(n)] for s in states])


def straight_is_valid(
    is_valid: Callable[[Array], bool], a: Array, b: Array, resolution: float = CHECK_RESOLUTION_RAD
) -> bool:
    """Whether the joint-space segment a → b stays valid (checked every `resolution`)."""
    steps = max(2, int(np.ceil(np.linalg.norm(b - a) / resolution)) + 1)
    return all(is_valid(a + t * (b - a)) for t in np.linspace(0.0, 1.0, steps))
