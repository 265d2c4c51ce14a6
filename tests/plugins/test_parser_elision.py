"""Objects left unsaid after an earlier clause, as a listener supplies them (issue 26).

"place the pan on the stove and turn on": a device verb switches the latest-mentioned device;
"take the mug and put on the tray": any other verb acts on what the clause before handled. The
object is elided only after another clause; first in a sentence nothing is filled in.
"""

from __future__ import annotations

import pytest
from parser_helpers import Parse, clauses, only


def second(parse: Parse, text: str) -> dict[str, object]:
    found = clauses(parse, text)
    assert len(found) == 2, found
    return found[1]


@pytest.mark.parametrize(
    ("text", "action", "device"),
    [
        ("place the pan on the stove and turn on", "turn on", "stove"),
        ("place the pan on the stove and switch on", "switch on", "stove"),
        ("put the pan on the stove and turn off", "turn off", "stove"),
        ("put the mug in the microwave and start", "start", "microwave"),
        ("put the drill on the table and switch on", "switch on", "drill"),  # no device table
        ("take the mug, go to the stove and turn on", "turn on", "stove"),  # an ignored part's
    ],
)
def test_a_device_verb_switches_the_latest_mentioned_device(
    parse: Parse, text: str, action: str, device: str
) -> None:
    c = second(parse, text)
    assert (c["action"], c["category"], c["active"], c["passive"]) == (
        action,
        "device_use",
        device,
        None,
    )


def test_the_pronoun_form_is_unchanged(parse: Parse) -> None:
    c = second(parse, "place a pan on the stove and turn it on")
    assert (c["action"], c["active"]) == ("turn on", "stove")


@pytest.mark.parametrize(
    ("text", "action", "passive", "relation"),
    [
        ("take the mug and put on the tray", "put", "tray", "on"),
        ("take the mug and put into the box", "put", "box", "inside_of"),
        ("take the mug and put down", "put down", None, None),
        ("go to the mug and pick up", "pick up", None, None),
    ],
)
def test_a_moving_verb_moves_what_was_handled_before(
    parse: Parse, text: str, action: str, passive: str | None, relation: str | None
) -> None:
    c = clauses(parse, text)[-1]
    assert (c["action"], c["category"], c["active"]) == (action, "pick_and_place", "mug")
    assert (c["passive"], c["relation"]) == (passive, relation)


def test_an_elided_clause_may_be_followed_by_another(parse: Parse) -> None:
    found = clauses(parse, "take the mug, put on the tray and push the button")
    assert [(c["action"], c["active"]) for c in found] == [
        ("take", "mug"),
        ("put", "mug"),
        ("push", "button"),
    ]


def test_the_elided_object_keeps_attributes_but_not_its_locating_relation(parse: Parse) -> None:
    c = second(parse, "take the red mug that is behind the plate and put on the tray")
    assert (c["active"], c["active_attributes"], c["passive"]) == ("mug", ["red"], "tray")
    assert "active_locate" not in c


def test_a_tool_verb_acts_on_what_was_taken_unless_it_is_the_tool(parse: Parse) -> None:
    washed = second(parse, "take the mug and wash")
    assert (washed["category"], washed["active"], washed["passive"]) == ("tool_use", None, "mug")
    cut = second(parse, "take the knife and cut")
    assert (cut["active"], cut["passive"], cut["implicit_tool"]) == ("knife", None, True)


def test_use_alone_uses_what_was_taken(parse: Parse) -> None:
    c = second(parse, "take the spray and use")
    assert (c["action"], c["category"], c["active"]) == ("use", "device_use", "spray")


@pytest.mark.parametrize(
    "text",
    ["take the mug and go back", "pick up the cup and come back", "take the mug and turn around"],
)
def test_navigation_after_a_clause_is_still_ignored(parse: Parse, text: str) -> None:
    result = parse(text)
    assert len(result.clauses) == 1
    assert len(result.ignored) == 1


def test_first_in_a_sentence_nothing_is_filled_in(parse: Parse) -> None:
    c = only(parse, "switch on")
    assert (c["action"], c["active"]) == ("switch on", None)
