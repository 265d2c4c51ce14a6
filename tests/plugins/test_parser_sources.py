"""Sources that say where the object is: "from under the pizza", "off the other one" (issue 26).

A source is a locating phrase of the clause (`relation_role: locate`); a relation word after the
source preposition, or a source preposition that names one, fills `relation` with the same
canonical names as a goal. A bare "from the table" says no relation (CONTRACT.md).
"""

from __future__ import annotations

import pytest
from parser_helpers import Parse, clauses, only


@pytest.mark.parametrize(
    ("text", "active", "passive", "relation"),
    [
        ("take the tray from under the pizza", "tray", "pizza", "under"),
        ("take the mug from behind the plate", "mug", "plate", "behind"),
        ("take the cup from on top of the shelf", "cup", "shelf", "on"),
        ("take the mug from in front of the plate", "mug", "plate", "in_front_of"),
        ("pick the cup from next to the plate", "cup", "plate", "close_to"),
        ("take the book from the left of the plate", "book", "plate", "left_of"),
        ("grab the spoon from inside the drawer", "spoon", "drawer", "inside_of"),
    ],
)
def test_a_relation_after_from_locates_the_object(
    parse: Parse, text: str, active: str, passive: str, relation: str
) -> None:
    c = only(parse, text)
    assert (c["active"], c["passive"], c["relation"], c["relation_role"]) == (
        active,
        passive,
        relation,
        "locate",
    )
    assert "active_locate" not in c


def test_off_says_the_object_stood_on_the_reference(parse: Parse) -> None:
    c = only(parse, "take the block off the other one")
    assert (c["active"], c["passive"], c["passive_attributes"]) == ("block", "block", ["other"])
    assert (c["relation"], c["relation_role"]) == ("on", "locate")
    assert only(parse, "take the lid off the pot")["relation"] == "on"


@pytest.mark.parametrize("text", ["take the cup from the table", "take the steak out of the grill"])
def test_a_source_without_a_relation_word_stays_without_relation(parse: Parse, text: str) -> None:
    c = only(parse, text)
    assert (c["relation"], c["relation_role"]) == (None, "locate")
    assert c["passive"] in ("table", "grill")


def test_a_source_between_two_objects_names_both(parse: Parse) -> None:
    c = only(parse, "take the mug from between the plate and the tray")
    assert (c["relation"], c["relation_role"]) == ("between", "locate")
    assert (c["passive"], c["passive_2"]) == ("plate", "tray")


@pytest.mark.parametrize("text", ["take off the lid", "take the lid off"])
def test_off_as_a_particle_is_no_source(parse: Parse, text: str) -> None:
    c = only(parse, text)
    assert (c["action"], c["active"], c["passive"], c["relation"]) == (
        "take off",
        "lid",
        None,
        None,
    )


def test_the_object_taken_from_a_place_is_the_next_clauses_antecedent(parse: Parse) -> None:
    first, second = clauses(parse, "take the tray from under the pizza and put it on the table")
    assert (first["passive"], first["relation"]) == ("pizza", "under")
    assert (second["active"], second["passive"], second["relation"]) == ("tray", "table", "on")


@pytest.mark.parametrize(
    ("text", "located"),
    [
        (
            "move the mug from behind the plate to the tray",
            {"relation": "behind", "passive": "plate"},
        ),
        ("take the block off the plate to the tray", {"relation": "on", "passive": "plate"}),
        (
            "move the mug from between the plate and the cup to the tray",
            {"relation": "between", "passive": "plate", "passive_2": "cup"},
        ),
    ],
)
def test_a_source_beside_a_goal_locates_the_active_object(
    parse: Parse, text: str, located: dict[str, str]
) -> None:
    """The goal takes the clause's own relation; the source on the same verb still says which
    object is meant, as "the mug behind the plate" would (CONTRACT.md, active_locate)."""
    c = only(parse, text)
    assert (c["active"], c["passive"], c["relation"], c["relation_role"]) == (
        text.split()[2],
        "tray",
        None,
        "goal",
    )
    assert {k: c["active_locate"][k] for k in located} == located


def test_a_source_beside_a_goal_locates_each_conjunct(parse: Parse) -> None:
    for c in clauses(parse, "move the mug and the cup from behind the plate to the tray"):
        assert c["active_locate"] == {"relation": "behind", "passive": "plate"}


def test_a_locate_said_with_the_object_wins_over_the_source(parse: Parse) -> None:
    c = only(parse, "move the mug behind the plate from the shelf to the tray")
    assert c["active_locate"]["relation"] == "behind"
    assert c["active_locate"]["passive"] == "plate"
