"""The parser's action categories: WordNet groups, instruments, and verbs whose class follows
their object."""

from __future__ import annotations

import pytest
from parser_helpers import Parse, clauses, only

# --- categories -----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "category"),
    [
        ("take the spray", "pick_and_place"),
        ("grab the drill", "pick_and_place"),
        ("clean with the spray", "device_use"),
        ("use the drill", "device_use"),
        ("Use the screwdriver", "tool_use"),
        ("stir the soup with the spoon", "tool_use"),
        ("press the button on the toaster", "device_use"),
        ("start the blender", "device_use"),
        ("open the drawer", "pick_and_place"),
        ("push the block to the left", "pick_and_place"),
        ("yank the cable", "pick_and_place"),  # unlisted verb, below "pull" in WordNet
        ("rinse the cup", "tool_use"),  # unlisted verb, below "wash" in WordNet
        ("vacuum the floor", "device_use"),
    ],
)
def test_action_categories(parse: Parse, text: str, category: str) -> None:
    assert clauses(parse, text)[0]["category"] == category


def test_implicit_tool_comes_from_the_object_database(parse: Parse) -> None:
    c = only(parse, "cut the bread")
    assert (c["active"], c["passive"], c["category"]) == (None, "bread", "tool_use")
    assert c["implicit_tool"] is True and c["tool_candidates"] == ["knife"]


def test_a_result_phrase_is_not_a_goal(parse: Parse) -> None:
    c = only(parse, "Cut the pizza into 4 pieces.")
    assert (c["passive"], c["relation"], c["relation_role"]) == ("pizza", None, None)


# --- device verbs: a verb's class follows its object --------------------------------------------


@pytest.mark.parametrize(
    ("text", "category", "active"),
    [
        ("push the button", "device_use", "button"),
        ("pull the lever", "device_use", "lever"),
        ("squeeze the spray bottle", "device_use", "bottle"),
        ("shut off the boiler", "device_use", "boiler"),
        ("push the box", "pick_and_place", "box"),
        ("pull the drawer", "pick_and_place", "drawer"),
        ("push the button to the tray", "pick_and_place", "button"),  # a goal: it is moved
    ],
)
def test_a_pressing_verb_takes_its_class_from_its_object(
    parse: Parse, text: str, category: str, active: str
) -> None:
    c = only(parse, text)
    assert (c["category"], c["active"]) == (category, active)
