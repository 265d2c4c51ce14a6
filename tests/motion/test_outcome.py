"""The contract's end states on hand-made poses (no physics): each passes and each fails."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from nlmanip.geometry import Pose
from nlmanip.objectdb.extents import ObjectExtent, table_extent
from nlmanip.stages.outcome import Facts, end_state

Y = Pose((0.5, 0.0, 0.0))
X0 = Pose((0.5, 0.3, 0.0))
OTHER = Pose((0.8, -0.3, 0.0))
RESTING = Facts(held=None, touching_support=True, trigger_pressed=False, tool_at_target=None)


def run(
    relation: str | None,
    x1: Pose,
    facts: Facts = RESTING,
    category: str = "pick_and_place",
    other: Pose = OTHER,
    reference: str = "y",
) -> str | None:
    initial = {"x": X0, reference: Y, "z": OTHER}
    final = {"x": x1, reference: Y, "z": other}
    return end_state(
        category,
        relation,
        "x",
        reference if relation or category == "tool_use" else None,
        initial,
        final,
        facts,
    )


def tilted(position: tuple[float, float, float], degrees: float) -> Pose:
    """A pose turned about the x axis by `degrees`."""
    half = math.radians(degrees) / 2
    return Pose(position, (math.sin(half), 0.0, 0.0, math.cos(half)))


@pytest.mark.parametrize(
    "relation,good,bad",
    [
        ("left_of", (0.5, 0.15, 0.0), (0.5, -0.15, 0.0)),
        ("right_of", (0.52, -0.12, 0.0), (0.5, 0.12, 0.0)),
        ("in_front_of", (0.38, 0.02, 0.0), (0.62, 0.0, 0.0)),
        ("behind", (0.65, -0.05, 0.0), (0.4, 0.0, 0.0)),
        ("on", (0.52, 0.02, 0.03), (0.5, 0.3, 0.0)),
        ("inside_of", (0.5, 0.05, 0.02), (0.5, 0.35, 0.0)),
        ("close_to", (0.5, 0.12, 0.0), (0.5, 0.45, 0.0)),
        ("far_from", (0.5, 0.5, 0.0), (0.5, 0.2, 0.0)),
    ],
)
def test_placing_relations(
    relation: str, good: tuple[float, float, float], bad: tuple[float, float, float]
) -> None:
    assert run(relation, Pose(good)) is None
    why = run(relation, Pose(bad))
    assert why is not None and "missed the goal" in why


def test_on_the_table_means_anywhere_over_its_top() -> None:
    """The table's top (centre 0.5, 0.0; 0.85 × 1.4 m): X 30 cm from its centre is on it,
    X past its edge or fallen below its top is not; any other support keeps the 20 cm rule."""
    table = replace(RESTING, extents={"table": table_extent((0.85, 1.4, 0.05))})
    assert run("on", Pose((0.5, 0.3, -0.0005)), table, reference="table") is None
    off = run("on", Pose((0.5, 0.8, 0.0)), table, reference="table")
    assert "missed the goal" in (off or "")
    assert "missed the goal" in (run("on", Pose((0.5, 0.3, -0.1)), table, reference="table") or "")
    assert "missed the goal" in (run("on", Pose((0.5, 0.3, -0.0005))) or "")  # 20 cm rule


def test_a_placed_object_must_stand_as_it_stood() -> None:
    """A bottle lying on its side on the tray is not "on" it: upright within 25 degrees."""
    on = (0.52, 0.02, 0.03)
    assert run("on", tilted(on, 20.0)) is None
    why = run("on", tilted(on, 55.0))
    assert why == "tipped over: x ended 55° from upright (at most 25)"
    assert "tipped over" in (run("left_of", tilted((0.5, 0.15, 0.0), 90.0)) or "")


def test_under_means_over_the_middle_of_its_footprint_and_below_its_underside() -> None:
    """A shelf 16 × 40 cm with its board's underside 22 cm up; a 10 cm mug beneath it."""
    shelf = ObjectExtent(
        (-0.08, -0.2, 0.0), (0.08, 0.2, 0.24), 0.24, (-0.08, -0.2), (0.08, 0.2), False, 0.2,
        underside_z=0.22,
    )  # fmt: skip
    mug = ObjectExtent((-0.04, -0.04, 0.0), (0.04, 0.04, 0.1), 0.01, (0, 0), (0, 0), True, 0.04)
    facts = replace(RESTING, extents={"y": shelf, "x": mug}, reference_has_room_under=True)
    assert run("under", Pose((0.52, 0.15, 0.0)), facts) is None  # 15 cm aside: still beneath
    assert "missed the goal" in (run("under", Pose((0.5, 0.25, 0.0)), facts) or "")
    assert "missed the goal" in (run("under", Pose((0.5, 0.0, 0.24)), facts) or "")  # on top
    no_room = replace(facts, reference_has_room_under=False)
    assert run("under", Pose((0.52, 0.15, 0.0)), no_room) == "y has no room under it"


def test_a_placed_object_must_be_released() -> None:
    held = Facts(held="x", touching_support=False, trigger_pressed=False, tool_at_target=None)
    assert "not released" in (run("left_of", Pose((0.5, 0.15, 0.2)), held) or "")


def test_pick_needs_the_object_held_lifted_and_free() -> None:
    up = Pose((0.5, 0.3, 0.08))
    held = Facts(held="x", touching_support=False, trigger_pressed=False, tool_at_target=None)
    assert run(None, up, held) is None
    assert "not lifted" in (run(None, Pose((0.5, 0.3, 0.02)), held) or "")
    assert "dropped" in (run(None, up, RESTING) or "")
    slipping = Facts(held="x", touching_support=True, trigger_pressed=False, tool_at_target=None)
    assert "slipped" in (run(None, up, slipping) or "")


def test_device_use_needs_the_trigger_pressed() -> None:
    up = Pose((0.5, 0.3, 0.1))
    pressed = Facts(held="x", touching_support=False, trigger_pressed=True, tool_at_target=None)
    idle = Facts(held="x", touching_support=False, trigger_pressed=False, tool_at_target=None)
    assert run(None, up, pressed, "device_use") is None
    assert "trigger" in (run(None, up, idle, "device_use") or "")


def test_tool_use_needs_the_working_end_at_the_target() -> None:
    there = Facts(held="x", touching_support=False, trigger_pressed=False, tool_at_target=True)
    short = Facts(held="x", touching_support=False, trigger_pressed=False, tool_at_target=False)
    up = Pose((0.5, 0.05, 0.1))
    assert run(None, up, there, "tool_use") is None
    assert "missed the goal" in (run(None, up, short, "tool_use") or "")


def test_an_object_that_fell_on_the_way_is_dropped_even_where_it_landed_well() -> None:
    fell = Facts(None, True, False, None, dropped_in="lift")
    landed = run("left_of", Pose((0.5, 0.15, 0.0)), fell)
    assert (
        landed
        == "dropped: x fell out of the hand during lift (it landed where it should have been put)"
    )
    why = run("left_of", Pose((0.5, -0.15, 0.0)), fell)
    assert why is not None
    assert why.startswith("dropped: x fell out of the hand during lift (missed the goal: x is")
    knocked = run("left_of", Pose((0.5, 0.15, 0.0)), fell, other=Pose((0.9, -0.3, 0.0)))
    assert knocked == "dropped: x fell out of the hand during lift (knocked over: z moved 10.0 cm)"
    held_fell = Facts(None, True, False, None, dropped_in="transport")
    assert run(None, Pose((0.5, 0.3, 0.0)), held_fell) == "dropped: x is not in the hand"


def test_an_object_that_fell_to_the_floor_is_not_resting() -> None:
    why = run("left_of", Pose((0.5, 0.15, -0.75)))
    assert why == "not resting: x ended 75.0 cm below its start height"


def test_a_knocked_bystander_fails_the_run() -> None:
    why = run("left_of", Pose((0.5, 0.15, 0.0)), other=Pose((0.85, -0.3, 0.0)))
    assert why is not None and "knocked over: z" in why


def test_a_bystander_turned_ten_degrees_is_knocked_too() -> None:
    """Moved under 3 cm but turned: the contract's bystanders also turn less than 10°."""
    good = Pose((0.5, 0.15, 0.0))
    assert run("left_of", good, other=tilted((0.81, -0.3, 0.0), 8.0)) is None
    why = run("left_of", good, other=tilted((0.81, -0.3, 0.0), 12.0))
    assert why == "knocked over: z turned 12°"


def _between(x1: Pose) -> str | None:
    """X between Y (0.5, 0) and Y2 (0.5, -0.4)."""
    y2 = Pose((0.5, -0.4, 0.0))
    initial = {"x": X0, "y": Y, "y2": y2}
    final = {"x": x1, "y": Y, "y2": y2}
    return end_state("pick_and_place", "between", "x", "y", initial, final, RESTING,
                     reference_2="y2")  # fmt: skip


def test_between_is_near_the_segment_and_strictly_between_its_ends() -> None:
    assert _between(Pose((0.5, -0.2, 0.0))) is None
    assert _between(Pose((0.58, -0.1, 0.0))) is None  # 8 cm off the line
    for off in [(0.62, -0.2, 0.0), (0.5, 0.05, 0.0), (0.5, -0.45, 0.0)]:
        why = _between(Pose(off))
        assert why is not None and "missed the goal" in why and "y and y2" in why


def test_between_without_its_second_reference_is_not_judged_done() -> None:
    initial = {"x": X0, "y": Y}
    final = {"x": Pose((0.5, -0.2, 0.0)), "y": Y}
    why = end_state("pick_and_place", "between", "x", "y", initial, final, RESTING)
    assert why is not None and "second reference" in why


def test_a_measured_distance_holds_within_three_centimetres() -> None:
    def at(y: float) -> str | None:
        initial = {"x": X0, "y": Y, "z": OTHER}
        final = {"x": Pose((0.5, y, 0.0)), "y": Y, "z": OTHER}
        return end_state("pick_and_place", "left_of", "x", "y", initial, final, RESTING,
                         distance_m=0.15)  # fmt: skip

    assert at(0.15) is None and at(0.175) is None
    why = at(0.25)
    assert why is not None and "15 cm left of" in why


def test_a_relative_move_is_judged_from_where_the_object_stood() -> None:
    initial = {"x": X0, "z": OTHER}
    moved = {"x": Pose((0.5, 0.42, 0.0)), "z": OTHER}
    assert end_state("pick_and_place", "left_of", "x", "x", initial, moved, RESTING) is None
    stayed = {"x": X0, "z": OTHER}
    why = end_state("pick_and_place", "left_of", "x", "x", initial, stayed, RESTING)
    assert why is not None and "where it stood" in why


def test_a_turned_object_must_be_let_go_upright_with_every_bystander_in_place() -> None:
    from nlmanip.stages.outcome import set_down_turned

    start = {"x": Pose((0.6, 0.3, 0.0)), "z": Pose((0.8, -0.3, 0.0))}
    turned = {**start, "x": Pose((0.6, 0.3, 0.0), (0.0, 0.0, 1.0, 0.0))}  # a half turn
    assert set_down_turned("x", start, turned, None, None) is None
    assert (set_down_turned("x", start, turned, "x", None) or "").startswith("not released")
    fell = set_down_turned("x", start, turned, None, "transport") or ""
    assert fell.startswith("dropped: x fell out of the hand during transport")
    lying = {**start, "x": tilted((0.6, 0.3, 0.0), 80.0)}
    assert (set_down_turned("x", start, lying, None, None) or "").startswith("tipped over")
    pushed = {**turned, "z": Pose((0.9, -0.3, 0.0))}
    assert (set_down_turned("x", start, pushed, None, None) or "").startswith("knocked over: z")


def test_a_failure_says_where_the_object_ended() -> None:
    from nlmanip.stages.outcome import where_it_ended
    from nlmanip.stages.simulate import SimulationOutcome

    stood = Pose.from_yaw(0.5, 0.0, 0.0)
    on_its_side = Pose((0.62, 0.0, 0.03), (math.sin(math.pi / 4), 0.0, 0.0, math.cos(math.pi / 4)))

    def outcome(final: Pose, held: str | None = None) -> SimulationOutcome:
        return SimulationOutcome(False, "x", {"mug_1": stood}, {"mug_1": final}, held, False, None)

    assert where_it_ended(outcome(on_its_side), "mug_1") == (
        "mug_1 ended 12 cm from where it stood, tipped over 90°"
    )
    assert where_it_ended(outcome(stood), "mug_1") == "mug_1 ended where it stood, upright"
    assert where_it_ended(outcome(stood, held="mug_1"), "mug_1") == "mug_1 ended in the hand"
    assert where_it_ended(outcome(stood), "tray_1") is None  # not in this outcome
