"""What the parser refuses, and what people say around a command: vocatives, requests,
polite prefaces, measured distances and amounts."""

from __future__ import annotations

import pytest
from parser_helpers import Parse, clauses, only

from nlmanip.errors import EmptyInput, InputTooLong, NoActionFound, ParseError

# --- bad input ------------------------------------------------------------------------------


@pytest.mark.parametrize("text", ["", "   ", "?!...", "🙂🙂🙂", "please"])
def test_empty_input_is_a_typed_error(parse: Parse, text: str) -> None:
    with pytest.raises(EmptyInput):
        parse(text)


def test_verbless_fragment(parse: Parse) -> None:
    with pytest.raises(NoActionFound, match="say what to do"):
        parse("the red cup")


def test_over_long_input_is_refused_quickly(parse: Parse) -> None:
    with pytest.raises(InputTooLong) as info:
        parse("take the mug and " * 200)
    assert info.value.limit == 60


def test_negation_is_refused_with_advice(parse: Parse) -> None:
    with pytest.raises(ParseError, match="say what to do instead"):
        parse("don't touch the knife")


def test_contractions_are_spelled_out(parse: Parse) -> None:
    c = only(parse, "bring me the phone that's on the table")
    assert (c["active"], c["active_locate"]) == ("phone", {"relation": "on", "passive": "table"})


def test_measure_phrases_and_units(parse: Parse) -> None:
    assert only(parse, "rotate the pink block 90 degrees to the left")["direction"] == "left"
    c = only(parse, "Preheat the oven to 180 degrees.")
    assert c["relation_role"] is None and c["category"] == "device_use"
    assert only(parse, "Pipette 5 ml of the solution into the test tube.")["active"] == "solution"


def test_reciprocals_refer_to_the_clause_itself(parse: Parse) -> None:
    c = only(parse, "stack the blocks on top of each other")
    assert (c["active"], c["passive"], c["relation"]) == ("block", "block", "on")


def test_fronted_location_and_topic(parse: Parse) -> None:
    c = only(parse, "in the slider grasp the blue block")
    assert c["active_locate"] == {"relation": "inside_of", "passive": "slider"}
    c = only(parse, "the cup on the table, give it to me")
    assert (c["active"], c["recipient"]) == ("cup", "me")


def test_instrument_makes_a_pick_verb_tool_use(parse: Parse) -> None:
    c = only(parse, "Flip the pancake with the spatula.")
    assert (c["active"], c["passive"], c["category"]) == ("spatula", "pancake", "tool_use")


def test_the_held_tool_is_the_implicit_tool(parse: Parse) -> None:
    c = clauses(parse, "take the knife and cut the bread")[1]
    assert (c["active"], c["passive"], c["implicit_tool"]) == ("knife", "bread", True)


# --- what people say around a command: vocatives, requests, measured distances -----------------


@pytest.mark.parametrize(
    "text", ["michael carry me the phone", "tiago, bring me the phone", "robot, bring me the phone"]
)
def test_a_vocative_is_neither_a_clause_nor_an_object(parse: Parse, text: str) -> None:
    c = only(parse, text)
    assert (c["active"], c["recipient"]) == ("phone", "me")
    assert parse(text).ignored == ()


def test_an_existential_lead_in_is_no_vocative(parse: Parse) -> None:
    result = parse("there is a cup on the table, take it")
    assert [c.active for c in result.clauses] == ["cup"]


@pytest.mark.parametrize(
    ("text", "action", "recipient"),
    [
        ("I need the drill", "need", "me"),
        ("i want the mug on the tray", "want", "me"),
        ("we would like the cup", "like", "us"),
    ],
)
def test_a_request_keeps_its_verb_and_the_speaker_is_the_recipient(
    parse: Parse, text: str, action: str, recipient: str
) -> None:
    c = only(parse, text)
    assert (c["action"], c["category"], c["recipient"]) == (action, "pick_and_place", recipient)
    assert c["active"] in ("drill", "mug", "cup")


def test_a_request_with_its_own_recipient_keeps_it(parse: Parse) -> None:
    assert only(parse, "bring me the cup")["recipient"] == "me"
    assert "recipient" not in only(parse, "take the cup")


@pytest.mark.parametrize(
    ("text", "relation", "metres"),
    [
        ("put the bottle 10 cm left of the mug", "left_of", 0.1),
        ("put the bottle 5 centimeters to the right of the mug", "right_of", 0.05),
        ("place the mug 0.2 m behind the plate", "behind", 0.2),
    ],
)
def test_a_measured_distance_is_a_field_of_the_clause_not_an_object(
    parse: Parse, text: str, relation: str, metres: float
) -> None:
    c = only(parse, text)
    assert (c["relation"], c["distance_m"]) == (relation, metres)
    assert c["active"] in ("bottle", "mug") and c["passive"] in ("mug", "plate")


def test_an_amount_of_something_is_no_distance(parse: Parse) -> None:
    assert "distance_m" not in only(parse, "cut 10 cm of tape")


@pytest.mark.parametrize(
    ("text", "relation"),
    [
        ("move the bottle to the left", "left_of"),
        ("move the bottle a bit to the right", "right_of"),
        ("shift the mug forward", "behind"),
    ],
)
def test_a_move_without_a_reference_is_relative_to_the_object_itself(
    parse: Parse, text: str, relation: str
) -> None:
    c = only(parse, text)
    assert c["active"] == c["passive"]
    assert (c["relation"], c["relation_role"]) == (relation, "goal")


def test_a_relative_move_of_a_pronoun_refers_to_its_antecedent(parse: Parse) -> None:
    c = clauses(parse, "take the cup and move it 10 cm to the left")
    assert (c[1]["active"], c[1]["passive"], c[1]["distance_m"]) == ("cup", "cup", 0.1)


@pytest.mark.parametrize(
    "text", ["rotate the pink block to the left", "slide the door to the left"]
)
def test_a_turn_or_a_push_gives_a_direction_not_a_reference(parse: Parse, text: str) -> None:
    c = only(parse, text)
    assert (c["direction"], c["passive"], c["relation"]) == ("left", None, None)


@pytest.mark.parametrize(
    "text",
    ["you should bring me the cup", "you can bring me the cup", "could you bring me the cup"],
)
def test_modal_prefaces_are_politeness(parse: Parse, text: str) -> None:
    c = only(parse, text)
    assert (c["action"], c["active"], c["recipient"]) == ("bring", "cup", "me")


def test_a_recipient_survives_a_source(parse: Parse) -> None:
    c = only(parse, "bring me the coke from the fridge")
    assert (c["active"], c["recipient"], c["passive"], c["relation_role"]) == (
        "coke", "me", "fridge", "locate",
    )  # fmt: skip


@pytest.mark.parametrize(
    ("text", "active", "quantity"),
    [
        ("add 500 ml of water to the pot", "water", "500 ml"),
        ("pour 200 ml of milk into the glass", "milk", "200 ml"),
        ("cut 10 cm of tape", None, "10 cm"),
    ],
)
def test_an_amount_is_kept_as_said_and_the_substance_is_the_object(
    parse: Parse, text: str, active: str | None, quantity: str
) -> None:
    c = only(parse, text)
    assert c["quantity"] == quantity and "distance_m" not in c
    assert c["active"] == active or c["passive"] == "tape"
