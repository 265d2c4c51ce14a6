"""The order both planners try their grasps in, and the physics check that reorders them.

What is preferred does not depend on planning grasp and motion together, so the integrated
planner and the decoupled baseline share it: a grasp that presses a device's trigger from
the side comes last, then pick grasps that cannot carry the object's weight `CARRY_MARGIN`
times over (strongest first), then weak ones (ε under `FIRM_EPSILON`); firm grasps go first,
in the order they were found — but once `PATIENCE` grasps in a row were held back, those
are offered before more are planned (a use's family is dozens). The grasp checker
(`nlmanip.stages.grasp_check`) then tries the first few in physics, loaded the way gravity
will pull when the grasp is used: those that hold are offered at once, those that slip only
after every other.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass

from nlmanip.stages.grasp import Grasp
from nlmanip.stages.grasp_check import GraspVerdict

#: A grasp below this ε (Ferrari–Canny L1) is tried only after the firmer ones: the first
#: reachable direction is not worth a grasp the object slips out of.
FIRM_EPSILON = 0.03
#: A pick grasp should hold this many times the object's weight (`weight.carry_margin`). The
#: drill picks that swung out of the hand on the bench layouts had 0.2-2.1, the picks that hold
#: in the paper's scene (drill, spray, bottle) 2.96 and more; waiting at 2.5 went looking for a
#: stronger grasp so often that the drill's planning took twice as long, while 1.5 keeps its
#: time and two of the drops.
CARRY_MARGIN = 1.5
#: After this many grasps in a row held back, those held back are offered before the next
#: is planned: more than a pick's 10 map directions, so a pick's order is the full one.
PATIENCE = 12
#: Grasps tried in physics per object and request: each costs about a second; past these the
#: rest come in their preferred order, unchecked.
CHECKS_PER_OBJECT = 3


@dataclass
class CheckTally:
    """What the physics checks of one request cost: how many ran (`cached` of them answered
    from the cache), how many grasps held, and the wall time [s]."""

    checks: int = 0
    held: int = 0
    cached: int = 0
    seconds: float = 0.0


def preferred(
    candidates: Iterable[Grasp],
    presses_front: Callable[[Grasp], bool] | None = None,
    carry_margin: Callable[[Grasp], float] | None = None,
) -> Iterator[Grasp]:
    """`candidates` in the preferred order (the module docstring); `presses_front` is given
    for a device's use grasps, `carry_margin` for pick grasps."""
    weak: list[Grasp] = []
    heavy: list[tuple[float, Grasp]] = []
    later: list[Grasp] = []

    def held_back() -> Iterator[Grasp]:
        yield from weak
        # the one that carries most first: ε says nothing about the weight
        yield from (g for _, g in sorted(heavy, key=lambda mg: -mg[0]))
        yield from later
        weak.clear()
        heavy.clear()
        later.clear()

    waiting = 0
    for grasp in candidates:
        if presses_front is not None and not presses_front(grasp):
            later.append(grasp)  # a trigger pressed from the side slips: try those last
        elif carry_margin is not None and (margin := carry_margin(grasp)) < CARRY_MARGIN:
            heavy.append((margin, grasp))  # lifted, the object would swing out of it
        elif grasp.epsilon < FIRM_EPSILON:
            weak.append(grasp)
        else:
            waiting = 0
            yield grasp
            continue
        waiting += 1
        if waiting >= PATIENCE:
            # a use's family runs to dozens of grasps, each planned on demand: offer what
            # waited rather than plan them all in search of a preferred one
            waiting = 0
            yield from held_back()
    yield from held_back()


def physics_first(
    grasps: Iterable[Grasp],
    check: Callable[[Grasp], GraspVerdict] | None,
    tally: CheckTally,
    budget: int = CHECKS_PER_OBJECT,
    worth: Callable[[Grasp], bool] | None = None,
) -> Iterator[Grasp]:
    """`grasps` with the first `budget` of them that are `worth` it tried in physics: each
    that holds comes at once, each that slips after all the others (least slip first); one
    not worth it comes as it is, untried. No checker: as given. Near a bystander most
    grasps cannot be reached: tried anyway, they used up the budget on the bench's
    layout 20, and the drill was then picked with an untried grasp that dropped it."""
    slipped: list[tuple[float, Grasp]] = []
    checked = 0
    for grasp in grasps:
        if check is None or checked >= budget or (worth is not None and not worth(grasp)):
            yield grasp
            continue
        checked += 1
        started = time.perf_counter()
        verdict = check(grasp)
        tally.seconds += time.perf_counter() - started
        tally.checks += 1
        tally.cached += verdict.cached
        if verdict.holds:
            tally.held += 1
            yield grasp
        else:
            slipped.append((verdict.slip_m, grasp))
    yield from (g for _, g in sorted(slipped, key=lambda sg: sg[0]))
