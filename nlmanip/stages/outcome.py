"""The end states `CONTRACT.md` fixes, checked on settled poses: did the instruction happen?

Pure functions of poses, object extents and a few physical facts the simulator measured (what
is held, how hard the trigger was pressed, where the tool's working end got to), so they are
testable without physics and the same for every simulator. X is the active object, Y the
reference. Where X ends relative to Y is decided by `nlmanip.relations.relation_holds`, the
same predicate the spatial stage samples its goals with: a goal it offers is a place the judge
accepts, by construction.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from nlmanip.geometry import Pose, rotation_matrix
from nlmanip.objectdb.extents import POINT, ObjectExtent
from nlmanip.relations import relation_holds
from nlmanip.stages.simulate import SimulationOutcome
from nlmanip.stages.spatial import Placement, Viewpoint, named_references

LIFTED_M = 0.05
RESTING_DZ_M = 0.10
#: A placed object stands within this of the tilt it started with (CONTRACT.md) [deg].
UPRIGHT_DEG = 25.0
#: Every other object moves less than this [m] and turns less than this [deg].
BYSTANDER_M = 0.03
BYSTANDER_DEG = 10.0


@dataclass(frozen=True)
class Facts:
    """What the simulator saw at the end: the held object's id, whether X still touches a
    support, whether the trigger finger pressed A (≥ 2 N for ≥ 0.2 s), whether the tool's E
    area reached Y's top, whether Y has room under it; `dropped_in`: the phase by whose end X,
    carried in it, had left the hand (None: it stayed in until let go). `extents` gives each
    object's shape in its own frame (one not given counts as a point at its frame origin) and
    `viewer` the frame the directions are taken in (None: the robot's, the world frame)."""

    held: str | None
    touching_support: bool
    trigger_pressed: bool
    tool_at_target: bool | None
    reference_has_room_under: bool = False
    dropped_in: str | None = None
    extents: Mapping[str, ObjectExtent] = field(default_factory=dict)
    viewer: Viewpoint | None = None

    def placement(self, object_id: str, pose: Pose) -> Placement:
        return Placement(object_id, pose, self.extents.get(object_id, POINT), "")


def end_state(
    category: str,
    relation: str | None,
    active: str,
    reference: str | None,
    initial: Mapping[str, Pose],
    final: Mapping[str, Pose],
    facts: Facts,
    moved_by_plan: tuple[str, ...] = (),
    reference_2: str | None = None,
    distance_m: float | None = None,
) -> str | None:
    """None when the clause's end state holds, else why not (`simulation.failure`). Where X
    fell out of the hand on the way, that comes first — where it ended follows from it — and
    it fails the run even where X landed in the goal: it was let go of only at the planned
    release, or the instruction was not done. `reference_2`: `between`'s second reference;
    `distance_m`: a measured offset from the reference; a reference that is X itself is where X
    stood before ("move the mug to the left")."""
    dz = final[active].position[2] - initial[active].position[2]
    why = _active_state(
        category, relation, (active, reference, reference_2), initial, final, facts, dz,
        distance_m,
    )  # fmt: skip
    why = why or _knocked(active, initial, final, moved_by_plan)
    if facts.dropped_in and not (why or "").startswith("dropped"):
        fell = f"dropped: {active} fell out of the hand during {facts.dropped_in}"
        return f"{fell} ({why})" if why else f"{fell} (it landed where it should have been put)"
    return why


def _knocked(
    active: str, initial: Mapping[str, Pose], final: Mapping[str, Pose], moved: tuple[str, ...]
) -> str | None:
    """The first bystander (neither X nor moved by the plan) that moved `BYSTANDER_M` or
    more, or turned `BYSTANDER_DEG` or more."""
    for oid, before in initial.items():
        if oid == active or oid in moved:
            continue
        distance = _distance(before, final[oid])
        if distance >= BYSTANDER_M:
            return f"knocked over: {oid} moved {distance * 100:.1f} cm"
        turned = _turned_deg(before, final[oid])
        if turned >= BYSTANDER_DEG:
            return f"knocked over: {oid} turned {turned:.0f}°"
    return None


def _active_state(
    category: str,
    relation: str | None,
    ids: tuple[str, str | None, str | None],
    initial: Mapping[str, Pose],
    final: Mapping[str, Pose],
    facts: Facts,
    dz: float,
    distance_m: float | None = None,
) -> str | None:
    """`ids`: the active object, the reference and `between`'s second reference."""
    active, reference, reference_2 = ids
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
    return placed(relation, active, reference, initial, final, facts, dz, reference_2, distance_m)


def placed(
    relation: str,
    active: str,
    reference: str,
    initial: Mapping[str, Pose],
    final: Mapping[str, Pose],
    facts: Facts,
    dz: float,
    reference_2: str | None = None,
    distance_m: float | None = None,
) -> str | None:
    """The contract's placing relations, on the settled poses."""
    x = facts.placement(active, final[active])
    # a move relative to itself is measured from where X stood before it
    y = facts.placement(reference, (initial if reference == active else final)[reference])
    y2 = None if reference_2 is None else facts.placement(reference_2, final[reference_2])
    rel = relation.replace("_", " ")
    if relation == "above":
        if facts.held != active:
            return f"dropped: {active} should be held above {reference}"
        if not relation_holds("above", x, y, facts.viewer):
            return f"missed the goal: {active} is not held above {reference}"
        return None
    if facts.held == active:
        return f"not released: {active} is still in the hand"
    if relation in ("below", "under") and not facts.reference_has_room_under:
        return f"{reference} has no room under it"
    if relation not in ("on", "inside_of", "below", "under") and abs(dz) >= RESTING_DZ_M:
        way = "below" if dz < 0 else "above"
        return f"not resting: {active} ended {abs(dz) * 100:.1f} cm {way} its start height"
    tilt = _tilt_deg(initial[active], final[active])
    if tilt > UPRIGHT_DEG:
        return f"tipped over: {active} ended {tilt:.0f}° from upright (at most {UPRIGHT_DEG:.0f})"
    start = facts.placement(active, initial[active])
    try:
        done = relation_holds(
            relation, x, y, facts.viewer, start=start, reference_2=y2, distance_m=distance_m
        )
    except ValueError as exc:
        return f"cannot judge {relation!r}: {exc}"
    if not done and y2 is not None:
        return f"missed the goal: {active} is not {rel} {named_references(reference, reference_2)}"
    if not done:
        view = facts.viewer or Viewpoint()
        delta = x.center_xy - y.center_xy
        along, across = float(delta @ view.forward), float(delta @ view.left)
        measured = "" if distance_m is None else f"{distance_m * 100:.0f} cm "
        where = "where it stood" if reference == active else reference
        return (
            f"missed the goal: {active} is not {measured}{rel} {where} "
            f"(Δx {along:+.2f}, Δy {across:+.2f} m)"
        )
    return None


def set_down_turned(
    active: str,
    initial: Mapping[str, Pose],
    final: Mapping[str, Pose],
    held: str | None,
    dropped_in: str | None,
) -> str | None:
    """None when a reorientation (`nlmanip.reorient`) left `active` where the next plan can
    use it: let go only at the planned release, standing as upright as it stood, every
    bystander in place; else why not."""
    if dropped_in is not None:
        return f"dropped: {active} fell out of the hand during {dropped_in} while being turned"
    if held == active:
        return f"not released: {active} is still in the hand after being turned"
    tilt = _tilt_deg(initial[active], final[active])
    if tilt > UPRIGHT_DEG:
        return (
            f"tipped over: {active} ended {tilt:.0f}° from upright after being turned "
            f"(at most {UPRIGHT_DEG:.0f})"
        )
    return _knocked(active, initial, final, ())


def _tilt_deg(before: Pose, after: Pose) -> float:
    """How far the object's own up axis turned [deg]."""
    up_before = rotation_matrix(before.orientation)[:, 2]
    up_after = rotation_matrix(after.orientation)[:, 2]
    return math.degrees(math.acos(float(np.clip(up_before @ up_after, -1.0, 1.0))))


def _turned_deg(before: Pose, after: Pose) -> float:
    """The angle of the rotation from one orientation to the other [deg]."""
    dot = abs(float(np.dot(before.orientation, after.orientation)))
    return math.degrees(2 * math.acos(min(1.0, dot)))


def _distance(a: Pose, b: Pose) -> float:
    return math.dist(a.position, b.position)


def where_it_ended(outcome: SimulationOutcome, object_id: str) -> str | None:
    """Where `object_id` ended, for a person reading a failure: "spray_bottle_1 ended in the
    hand", "… 12 cm from where it stood, tipped over 85°", "… where it stood, upright"; None
    when the outcome does not know it."""
    if outcome.held == object_id:
        return f"{object_id} ended in the hand"
    before = outcome.initial_poses.get(object_id)
    after = outcome.final_poses.get(object_id)
    if before is None or after is None:
        return None
    moved_cm = 100 * _distance(before, after)
    where = f"{moved_cm:.0f} cm from where it stood" if moved_cm >= 1 else "where it stood"
    tilt = _tilt_deg(before, after)
    how = f"tipped over {tilt:.0f}°" if tilt > UPRIGHT_DEG else "upright"
    return f"{object_id} ended {where}, {how}"
