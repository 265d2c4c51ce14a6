"""The contract's end states on hand-made poses (no physics): each passes and each fails."""

from __future__ import annotations

import pytest

from nlmanip.geometry import Pose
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
) -> str | None:
    initial = {"x": X0, "y": Y, "z": OTHER}
    final = {"x": x1, "y": Y, "z": other}
    return end_state(
        category,
        relation,
        "x",
        "y" if relation or category == "tool_use" else None,
        initial,
        final,
        facts,
    )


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


def test_on_a_support_as_wide_as_the_table_means_anywhere_over_it() -> None:
    """Y is the table's top (centre 0.5, 0.0; 0.85 × 1.4 m): X 30 cm from its centre is on it,
    X past its edge or fallen below its top is not."""
    table = Facts(
        held=None,
        touching_support=True,
        trigger_pressed=False,
        tool_at_target=None,
        reference_half_extents_m=(0.425, 0.7),
    )
    assert run("on", Pose((0.5, 0.3, -0.0005)), table) is None
    assert "missed the goal" in (run("on", Pose((0.5, 0.8, 0.0)), table) or "")
    assert "missed the goal" in (run("on", Pose((0.5, 0.3, -0.05)), table) or "")
    assert "missed the goal" in (run("on", Pose((0.5, 0.3, -0.0005))) or "")  # 20 cm rule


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


def test_an_object_that_fell_on_the_way_is_dropped_whatever_it_hit() -> None:
    fell = Facts(None, True, False, None, dropped_in="lift")
    assert run("left_of", Pose((0.5, 0.15, 0.0)), fell) is None  # landed where it should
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
