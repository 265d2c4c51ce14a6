"""One test per language rule of the NLTK parser (issue: language stage): relations, clauses,
anaphora, verbs. Categories, input and requests are in the files beside this one."""

from __future__ import annotations

import pytest
from parser_helpers import Parse, clauses, only

# --- spatial relations: every surface form maps to a canonical name -----------------------------

RELATION_FORMS = {
    "on": "on", "onto": "on", "on top of": "on", "on the top of": "on", "upon": "on",
    "in the center of": "on", "in the middle of": "on",
    "above": "above", "over": "above",
    "in": "inside_of", "into": "inside_of", "inside": "inside_of", "inside of": "inside_of",
    "within": "inside_of",
    "under": "under", "underneath": "under", "beneath": "under", "below": "below",
    "behind": "behind", "at the back of": "behind", "in front of": "in_front_of",
    "at the front of": "in_front_of",
    "near": "close_to", "next to": "close_to", "close to": "close_to", "beside": "close_to",
    "by": "close_to", "near to": "close_to",
    "far from": "far_from", "far away from": "far_from", "away from": "far_from",
    "to the left of": "left_of", "on the left of": "left_of", "at the left of": "left_of",
    "on the left side of": "left_of", "left of": "left_of",
    "to the right of": "right_of", "at the right of": "right_of",
    "on the right side of": "right_of", "right of": "right_of",
}  # fmt: skip


@pytest.mark.parametrize(("surface", "relation"), RELATION_FORMS.items())
def test_relation_surface_forms_are_canonical_goals(
    parse: Parse, surface: str, relation: str
) -> None:
    c = only(parse, f"put the bottle {surface} the tray")
    assert (c["active"], c["passive"], c["relation"], c["relation_role"]) == (
        "bottle",
        "tray",
        relation,
        "goal",
    )


def test_the_paper_left_of_without_article(parse: Parse) -> None:
    c = only(parse, "Put the bottle on the left of tray")
    assert (c["passive"], c["relation"]) == ("tray", "left_of")


# --- clauses ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "text",
    [
        "take the mug and put it on the tray",
        "take the mug, then put it on the tray",
        "take the mug and then put it on the tray",
        "take the mug. put it on the tray",
        "first take the mug, after that put it on the tray",
    ],
)
def test_several_clauses_in_order(parse: Parse, text: str) -> None:
    first, second = clauses(parse, text)
    assert (first["action"], first["active"]) == ("take", "mug")
    assert (second["action"], second["active"], second["passive"]) == ("put", "mug", "tray")


def test_relative_clause_locates_the_active_object(parse: Parse) -> None:
    c = clauses(parse, "Take the mug that is behind the plate and put it on the tray")
    assert c[0]["active_locate"] == {"relation": "behind", "passive": "plate"}
    assert c[0]["relation"] is None
    assert "active_locate" not in c[1]  # the pronoun does not repeat its antecedent's locate


@pytest.mark.parametrize(
    "text",
    [
        "take the mug which is behind the plate",
        "take the mug that is located behind the plate",
        "take the mug behind the plate",
        "take the mug placed behind the plate",
    ],
)
def test_relative_and_reduced_relative_forms(parse: Parse, text: str) -> None:
    assert only(parse, text)["active_locate"] == {"relation": "behind", "passive": "plate"}


def test_locating_and_goal_relation_in_one_clause(parse: Parse) -> None:
    c = only(parse, "take the laptop that is on the table on the couch")
    assert c["active_locate"] == {"relation": "on", "passive": "table"}
    assert (c["passive"], c["relation"], c["relation_role"]) == ("couch", "on", "goal")


def test_goal_verbs_read_a_trailing_pp_as_the_goal(parse: Parse) -> None:
    c = only(parse, "put the book on the chair near the dining table")
    assert (c["passive"], c["relation"]) == ("chair", "on")


def test_take_verbs_read_a_trailing_pp_as_locating(parse: Parse) -> None:
    c = only(parse, "grasp the spoon near the knife")
    assert c["active_locate"] == {"relation": "close_to", "passive": "knife"}
    assert c["passive"] is None


# --- anaphora -----------------------------------------------------------------------------------


def test_it_refers_to_the_previous_active_object(parse: Parse) -> None:
    c = clauses(parse, "grasp the pink block on the table and lift it up")
    assert (c[1]["action"], c[1]["active"], c[1]["active_attributes"]) == (
        "lift up",
        "block",
        ["pink"],
    )


def test_it_in_a_goal_refers_to_the_previous_object(parse: Parse) -> None:
    c = clauses(parse, "open the top drawer of the cabinet and put the bowl in it")
    assert (c[1]["active"], c[1]["passive"], c[1]["relation"]) == ("bowl", "drawer", "inside_of")


def test_closing_it_refers_to_the_container(parse: Parse) -> None:
    c = clauses(parse, "put the yellow and white mug in the microwave and close it")
    assert (c[1]["action"], c[1]["active"]) == ("close", "microwave")


def test_them_is_plural(parse: Parse) -> None:
    c = clauses(parse, "stack the left bowl on the right bowl and place them in the tray")
    assert (c[1]["active"], c[1]["plural"], c[1]["passive"]) == ("bowl", True, "tray")


def test_one_takes_its_head_from_the_antecedent(parse: Parse) -> None:
    c = clauses(parse, "take the red mug and put the blue one on the tray")
    assert (c[1]["active"], c[1]["active_attributes"]) == ("mug", ["blue"])


@pytest.mark.parametrize(
    ("text", "attribute"),
    [
        ("take off the block that is on top of the other one", "other"),
        ("take the red block on the blue one", "blue"),
    ],
)
def test_one_in_a_locating_phrase_is_of_the_located_noun(
    parse: Parse, text: str, attribute: str
) -> None:
    c = only(parse, text)
    assert (c["active"], c["active_locate"]["relation"]) == ("block", "on")
    assert c["active_locate"]["passive"] == "block"
    assert c["active_locate"]["passive_attributes"] == [attribute]


def test_a_pronoun_without_antecedent_is_kept_for_grounding(parse: Parse) -> None:
    c = only(parse, "now put it on the tray")
    assert c["active"] is None and c["anaphor"] == "it" and c["passive"] == "tray"


def test_an_object_of_an_ignored_navigation_part_is_an_antecedent(parse: Parse) -> None:
    result = parse("go towards the red block in the drawer and pick it up")
    (c,) = [x.to_json() for x in result.clauses]
    assert (c["action"], c["active"], c["active_attributes"]) == ("pick up", "block", ["red"])
    assert c["active_locate"] == {"relation": "inside_of", "passive": "drawer"}
    assert result.ignored == ("go towards the red block in the drawer",)


def test_an_existential_lead_in_introduces_the_object(parse: Parse) -> None:
    c = only(parse, "there are some napkins on the kitchen table can you bring them here")
    assert (c["action"], c["active"], c["plural"], c["deictic_goal"]) == (
        "bring",
        "napkin",
        True,
        "here",
    )
    assert c["active_locate"]["passive"] == "table"


# --- verbs ----------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "action"),
    [
        ("pick up the cup", "pick up"),
        ("pick the cup up", "pick up"),
        ("turn on the tv", "turn on"),
        ("turn the tv on", "turn on"),
        ("switch off the light", "switch off"),
        ("put down the cup", "put down"),
        ("let go of the pack of beer", "let go"),
    ],
)
def test_particle_verbs_keep_their_particle_split_or_not(
    parse: Parse, text: str, action: str
) -> None:
    assert only(parse, text)["action"] == action


def test_a_particle_is_not_taken_from_a_following_pp(parse: Parse) -> None:
    c = only(parse, "put the cup on the table")
    assert (c["action"], c["relation"]) == ("put", "on")


def test_recipients(parse: Parse) -> None:
    c = only(parse, "bring me a glass of water")
    assert (c["action"], c["active"], c["recipient"]) == ("bring", "glass", "me")
    assert only(parse, "give the cup to me")["recipient"] == "me"


def test_compound_nouns_keep_the_head_and_modifiers(parse: Parse) -> None:
    c = only(parse, "Use the spray bottle to clean the table")
    assert (c["action"], c["active"], c["active_attributes"]) == ("clean", "bottle", ["spray"])
    assert (c["passive"], c["category"]) == ("table", "device_use")


def test_use_x_to_v_y(parse: Parse) -> None:
    c = only(parse, "use the switch to turn on the light bulb")
    assert (c["action"], c["active"], c["passive"], c["passive_attributes"]) == (
        "turn on",
        "switch",
        "bulb",
        ["light"],
    )


def test_unseen_words_are_lemmatised_through_wordnet(parse: Parse) -> None:
    c = only(parse, "grab the remote controllers")
    assert (c["active"], c["active_attributes"], c["plural"]) == ("controller", ["remote"], True)
    assert only(parse, "take the knives")["active"] == "knife"


def test_navigation_only_parts_are_ignored(parse: Parse) -> None:
    result = parse("go to the kitchen and take the mug")
    assert result.ignored == ("go to the kitchen",)
    assert [c.action for c in result.clauses] == ["take"]
    result = parse("Start the microwave and wait for 30 seconds.")
    assert result.ignored == ("wait for 30 seconds",)


def test_source_and_bare_destination(parse: Parse) -> None:
    src = only(parse, "lift the red block from the table")
    assert (src["passive"], src["relation"], src["relation_role"]) == ("table", None, "locate")
    dest = only(parse, "take the mug to the sink")
    assert (dest["passive"], dest["relation"], dest["relation_role"]) == ("sink", None, "goal")


def test_direction_without_reference(parse: Parse) -> None:
    c = only(parse, "push the red block to the right")
    assert (c["direction"], c["passive"], c["relation"]) == ("right", None, None)


def test_location_attributes_are_not_relations(parse: Parse) -> None:
    c = only(parse, "put the black bowl at the back on the plate")
    assert (c["passive"], c["relation"]) == ("plate", "on")
    assert "back" in c["active_attributes"]


# --- between: a relation with two references (beyond the paper) --------------------------------


@pytest.mark.parametrize(
    "text",
    ["put the mug between the plate and the tray", "place the mug in between the plate and a tray"],
)
def test_between_names_both_references(parse: Parse, text: str) -> None:
    c = only(parse, text)
    assert (c["active"], c["relation"], c["relation_role"]) == ("mug", "between", "goal")
    assert (c["passive"], c["passive_2"]) == ("plate", "tray")


def test_between_keeps_each_references_attributes(parse: Parse) -> None:
    c = only(parse, "put the cup between the blue bowl and the red plate")
    assert (c["passive"], c["passive_attributes"]) == ("bowl", ["blue"])
    assert (c["passive_2"], c["passive_2_attributes"]) == ("plate", ["red"])


def test_between_locates_the_active_object(parse: Parse) -> None:
    c = clauses(parse, "pick up the bowl between the plate and the ramekin and put it on the plate")
    assert c[0]["active_locate"] == {
        "relation": "between",
        "passive": "plate",
        "passive_2": "ramekin",
        "passive_2_attributes": [],
    }
    assert "passive_2" not in c[1]


def test_a_one_reference_relation_has_no_second_reference(parse: Parse) -> None:
    assert "passive_2" not in only(parse, "put the mug next to the plate")
