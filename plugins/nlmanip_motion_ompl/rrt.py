"""OMPL's RRTConnect behind a plain function: joint-space paths between two configurations.

OMPL's conventions (camelCase, its global RNG, its logging) stay in this module. The RNG is
seeded before every query and simplification is bounded by iterations, not wall time, so a
seed reproduces a path exactly. The caller passes a plain `is_valid(q)` callable.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
#: Collision checks along an edge every this many radians of joint-space distance.
CHECK_RESOLUTION_RAD = 0.04
SIMPLIFY_STEPS = 60


def plan_path(
    is_valid: Callable[[Array], bool],
    start: Array,
    goal: Array,
    lower: Array,
    upper: Array,
    seed: int,
    budget_s: float,
) -> Array | None:
    """Waypoints (N, n) from `start` to `goal`, simplified, or None if none was found."""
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
    status = setup.solve(ob.timedPlannerTerminationCondition(budget_s))
    if not setup.haveExactSolutionPath():
        del status
        return None
    path = setup.getSolutionPath()
    simplifier = og.PathSimplifier(info)
    simplifier.reduceVertices(path, SIMPLIFY_STEPS)
    simplifier.partialShortcutPath(path, SIMPLIFY_STEPS)
    simplifier.collapseCloseVertices(path, SIMPLIFY_STEPS)
    states = path.getStates()
    return np.array([[s[i] for i in range(n)] for s in states])


def straight_is_valid(
    is_valid: Callable[[Array], bool], a: Array, b: Array, resolution: float = CHECK_RESOLUTION_RAD
) -> bool:
    """Whether the joint-space segment a → b stays valid (checked every `resolution`)."""
    steps = max(2, int(np.ceil(np.linalg.norm(b - a) / resolution)) + 1)
    return all(is_valid(a + t * (b - a)) for t in np.linspace(0.0, 1.0, steps))
