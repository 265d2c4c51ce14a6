"""The end states `CONTRACT.md` fixes, checked on settled poses: did the instruction happen?

Pure functions of poses and a few physical facts the simulator measured (what is held, how
hard the trigger was pressed, where the tool's working end got to), so they are testable
without physics and the same for every simulator. X is the active object, Y the reference.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from nlmanip.geometry import Pose

LIFTED_M = 0.05
RESTING_DZ_M = 0.10
BYSTANDER_M = 0.03


@dataclass(frozen=True)
class Facts:
    """What the simulator saw at the end: the held object's id, whether X still touches a
    support, whether the trigger finger pressed A (≥ 2 N for ≥ 0.2 s), whether the tool's E
    area reached Y's top, Y's top height [m], whether Y has room under it, and — for a support
    as wide as the table — Y's half extents in the world plane [m]: `on` it then means over
    it anywhere, not within 20 cm of its centre. `dropped_in`: the phase by whose end X, carried
    in it, had left the hand (None: it stayed in until let go)."""

    held: str | None
    touching_support: bool
    trigger_pressed: bool
    tool_at_target: bool | None
    reference_top_z: float | None = None
    reference_has_room_under: bool = False
    reference_half_extents_m: tuple[float, float] | None = None
    dropped_in: str | None = None


def end_state(
    category: str,
    relation: str | None,
    active: str,
    reference: str | None,
    initial: Mapping[str, Pose],
    final: Mapping[str, Pose],
    facts: Facts,
    moved_by_plan: tuple[str, ...] = (),
) -> str | None:
    """None when the clause's end state holds, else why not (`simulation.failure`); where X
    fell out of the hand on the way, that comes first: where it ended follows from it."""
    dz = final[active].position[2] - initial[active].position[2]
    why = _active_state(category, relation, active, reference, initial, final, facts, dz)
    why = why or _knocked(active, initial, final, moved_by_plan)
    if why and facts.dropped_in and not why.startswith("dropped"):
        return f"dropped: {active} fell out of the hand during {facts.dropped_in} ({why})"
    return why


def _knocked(
    active: str, initial: Mapping[str, Pose], final: Mapping[str, Pose], moved: tuple[str, ...]
) -> str | None:
    """The first bystander (neither X nor moved by the plan) that moved `BYSTANDER_M` or more."""
    for oid, before in initial.items():
        if oid == active or oid in moved:
            continue
        distance = _distance(before, final[oid])
        if distance >= BYSTANDER_M:
            return f"knocked over: {oid} moved {distance * 100:.1f} cm"
    return None


def _active_state(
    category: str,
    relation: str | None,
    active: str,
    reference: str | None,
    initial: Mapping[str, Pose],
    final: Mapping[str, Pose],
    facts: Facts,
    dz: float,
) -> str | None:
    if category == "device_use":
        if facts.held != active:
            return f"dropped: {active} is not in the hand"
        if dz < LIFTED_M:
            return f"not lifted: {active} rose {dz * 100:.1f} cm (needs {LIFTED_M * 100:.0f})"
        if not facts.trigger_pressed:
            return "trigger not pressed: the trigger finger did not press A with 2 N for 0.2 s"
        return None
    if category == "tool_use":
        if facts.held != active:
            return f"dropped: {active} is not in the hand"
        if dz < LIFTED_M and reference is None:
            return f"not lifted: {active} rose {dz * 100:.1f} cm"
        if reference is not None and not facts.tool_at_target:
            return f"missed the goal: {active}'s working end is not within 5 cm of {reference}"
        return None
    if relation is None:  # a pick only
        if facts.held != active:
            return f"dropped: {active} is not in the hand"
        if dz < LIFTED_M:
            return f"not lifted: {active} rose {dz * 100:.1f} cm (needs {LIFTED_M * 100:.0f})"
        if facts.touching_support:
            return f"slipped: {active} still touches a support"
        return None
    assert reference is not None
    return placed(relation, active, reference, initial, final, facts, dz)


def placed(
    relation: str,
    active: str,
    reference: str,
    initial: Mapping[str, Pose],
    final: Mapping[str, Pose],
    facts: Facts,
    dz: float,
) -> str | None:
    """The contract's placing relations, on the settled poses."""
    x, y = final[active].position, final[reference].position
    dx, dy = x[0] - y[0], x[1] - y[1]
    plane = math.hypot(dx, dy)
    rel = relation.replace("_", " ")
    if relation == "above":
        if facts.held != active:
            return f"dropped: {active} should be held above {reference}"
        top = facts.reference_top_z if facts.reference_top_z is not None else y[2]
        if plane > 0.10 or x[2] <= top:
            return f"missed the goal: {active} is not held above {reference}"
        return None
    if facts.held == active:
        return f"not released: {active} is still in the hand"
    if relation in ("below", "under"):
        if not facts.reference_has_room_under:
            return f"{reference} has no room under it"
        if plane > 0.20 or x[2] >= y[2] + 0.02:
            return f"missed the goal: {active} is not beneath {reference}"
        return None
    if relation not in ("on", "inside_of") and abs(dz) >= RESTING_DZ_M:
        way = "below" if dz < 0 else "above"
        return f"not resting: {active} ended {abs(dz) * 100:.1f} cm {way} its start height"
    over, higher = plane <= 0.20, x[2] > y[2]
    if facts.reference_half_extents_m is not None:
        hx, hy = facts.reference_half_extents_m
        # Y is the support's top: resting on it, X's origin settles a hair either side
        over, higher = abs(dx) <= hx and abs(dy) <= hy, x[2] > y[2] - 0.01
    checks = {
        "on": over and higher,
        "inside_of": plane <= 0.20 and y[2] - 0.05 <= x[2] <= y[2] + 0.20,
        "left_of": dy > 0.05 and abs(dx) < 0.25,
        "right_of": dy < -0.05 and abs(dx) < 0.25,
        "in_front_of": dx < -0.05 and abs(dy) < 0.25,
        "behind": dx > 0.05 and abs(dy) < 0.25,
        "close_to": plane <= 0.25 and plane < _plane(initial[active], initial[reference]),
        "far_from": plane > 0.35 and plane > _plane(initial[active], initial[reference]),
    }
    if relation not in checks:
        return f"unknown relation {relation!r}"
    if not checks[relation]:
        return f"missed the goal: {active} is not {rel} {reference} (Δx {dx:+.2f}, Δy {dy:+.2f} m)"
    return None


def _plane(a: Pose, b: Pose) -> float:
    return math.hypot(a.position[0] - b.position[0], a.position[1] - b.position[1])


def _distance(a: Pose, b: Pose) -> float:
    return math.dist(a.position, b.position)
