"""Grounding phrases in scenes: the contract's matching rule, attributes, locating, anaphora."""

from __future__ import annotations

from pathlib import Path

import pytest

from nlmanip.errors import AmbiguityError, GroundingError, NotExecutable, ObjectDBError
from nlmanip.pipeline import Pipeline
from nlmanip.scene import UnknownScene
from nlmanip.stages.ground import GroundingSession


@pytest.fixture(scope="module")
def pipe() -> Pipeline:
    return Pipeline()


def ids(
    pipe: Pipeline, text: str, scene: str = "tabletop", **kw
) -> list[tuple[str | None, str | None]]:  # type: ignore[no-untyped-def]
    result = pipe.ground(text, scene, **kw)
    return [(g.active, g.passive) if g else (None, None) for g in result.grounding]


def test_the_bottle_is_not_the_spray_bottle(pipe: Pipeline) -> None:
    assert ids(pipe, "take the bottle") == [("bottle_1", None)]
    assert ids(pipe, "take the spray bottle") == [("spray_bottle_1", None)]
    assert ids(pipe, "take the spray") == [("spray_bottle_1", None)]
    assert ids(pipe, "grab the power drill") == [("drill_1", None)]


def test_the_paper_instructions_ground_in_the_tabletop(pipe: Pipeline) -> None:
    assert ids(pipe, "put the spray on top of the tray") == [("spray_bottle_1", "tray_1")]
    assert ids(pipe, "put the drill to the right of the spray") == [("drill_1", "spray_bottle_1")]
    assert ids(pipe, "Take the mug that is behind the plate and put it on the tray") == [
        ("mug_1", None),
        ("mug_1", "tray_1"),
    ]
    assert ids(pipe, "clean with the spray") == [("spray_bottle_1", None)]


def test_where_an_object_is_taken_from_says_which_one(pipe: Pipeline) -> None:
    # the kitchen's two mugs: the blue one behind the bread, the red one to its left
    assert ids(pipe, "take the mug from behind the bread", "kitchen") == [("mug_2", "bread_1")]
    assert ids(pipe, "take the mug from the left of the bread", "kitchen")[0][0] == "mug_1"
    with pytest.raises(GroundingError) as info:
        pipe.ground("take the mug from in front of the bread", "kitchen")
    assert "no mug is in front of bread_1" in info.value.message


def test_wordnet_finds_hypernyms_not_siblings(pipe: Pipeline) -> None:
    assert ids(pipe, "take the food", "kitchen") == [("bread_1", None)]
    with pytest.raises(AmbiguityError) as ambiguous:
        pipe.ground("take the tool", "kitchen")
    assert {"knife_1", "screwdriver_1"} <= set(ambiguous.value.candidates)
    with pytest.raises(GroundingError) as info:
        pipe.ground("take the fork", "kitchen")
    assert "spoon_1" in info.value.candidates  # listed, not chosen


def test_colour_chooses_between_two_mugs_and_ambiguity_lists_them(pipe: Pipeline) -> None:
    assert ids(pipe, "take the red mug", "kitchen") == [("mug_1", None)]
    assert ids(pipe, "take the blue cup", "kitchen") == [("mug_2", None)]
    with pytest.raises(AmbiguityError) as info:
        pipe.ground("take the mug", "kitchen")
    assert set(info.value.candidates) == {"mug_1", "mug_2"}
    assert "red one" in info.value.message and "blue one" in info.value.message
    with pytest.raises(GroundingError, match="no green mug"):
        pipe.ground("take the green mug", "kitchen")


def test_side_and_distance_attributes(pipe: Pipeline) -> None:
    assert ids(pipe, "take the left mug", "kitchen") == [("mug_1", None)]
    assert ids(pipe, "take the right mug", "kitchen") == [("mug_2", None)]
    assert ids(pipe, "take the nearest mug", "kitchen") == [("mug_1", None)]


def test_a_locating_relation_picks_the_object_it_describes(pipe: Pipeline) -> None:
    assert ids(pipe, "take the mug behind the bread", "kitchen") == [("mug_2", None)]
    assert ids(pipe, "take the mug next to the glass", "kitchen") == [("mug_1", None)]
    with pytest.raises(GroundingError, match="no mug is in front of"):
        pipe.ground("take the mug in front of the spoon", "kitchen")


def test_pronouns_across_instructions_use_the_session(pipe: Pipeline) -> None:
    session = GroundingSession()
    assert ids(pipe, "take the spray", session=session) == [("spray_bottle_1", None)]
    assert ids(pipe, "now put it on the tray", session=session) == [("spray_bottle_1", "tray_1")]
    with pytest.raises(GroundingError, match="refers to nothing"):
        pipe.ground("put it on the tray", "tabletop")


def test_an_implicit_tool_is_taken_from_the_scene(pipe: Pipeline) -> None:
    assert ids(pipe, "cut the bread", "kitchen") == [("knife_1", "bread_1")]
    with pytest.raises(GroundingError, match="needs knife"):
        pipe.ground("cut the plate", "tabletop")


def test_the_table_is_a_reference_too(pipe: Pipeline) -> None:
    result = pipe.ground("put the mug on the table", "tabletop")
    assert result.grounding[0] is not None and result.grounding[0].passive == "table"
    assert result.goals[0]


def test_bare_destination_uses_on_for_supports(pipe: Pipeline) -> None:
    result = pipe.ground("bring the bottle to the tray", "tabletop")
    assert result.parse.clauses[0].relation is None and result.goals[0]
    tray_z = 0.01
    assert all(abs(g.pose.position[2] - tray_z) < 0.005 for g in result.goals[0])


def test_unknown_objects_and_scenes_list_what_exists(pipe: Pipeline, tmp_path: Path) -> None:
    with pytest.raises(GroundingError) as info:
        pipe.ground("take the banana", "tabletop")
    assert "drill_1" in info.value.message and "drill_1" in info.value.candidates
    with pytest.raises(UnknownScene, match="kitchen, pantry, tabletop"):
        pipe.ground("take the mug", "garage")
    with pytest.raises(NotExecutable, match="no room under"):
        pipe.ground("put the bottle under the tray", "tabletop")


def test_a_scene_file_of_ones_own(pipe: Pipeline, tmp_path: Path) -> None:
    f = tmp_path / "mine.yaml"
    f.write_text(
        "table: {center: [0.6, 0, -0.025], size: [0.8, 1.2, 0.05]}\nobjects:\n"
        "  - {id: cup_1, name: cup, pose: {position: [0.5, 0.1, 0], orientation: [0, 0, 0, 1]}}\n"
    )
    with pytest.raises(ObjectDBError, match="starts with mug_"):
        pipe.ground("take the cup", str(f))
    f.write_text(f.read_text().replace("cup_1", "mug_1"))
    assert ids(pipe, "take the cup", str(f)) == [("mug_1", None)]


TABLE = "table: {center: [0, 0, 0], size: [1, 1, 1]}\n"
MUG = "{id: mug_1, name: mug, pose: {position: [0, 0, 0]}"


@pytest.mark.parametrize(
    ("yaml_text", "field"),
    [
        (TABLE + "objects: []\n", "objects"),
        ("table: {center: [0, 0], size: [1, 1, 1]}\nobjects: [" + MUG + "}]\n", "table"),
        (
            TABLE + "objects: [" + MUG.replace("name: mug", "name: unicorn") + "}]\n",
            "objects[0].name",
        ),
        (TABLE + "objects: [" + MUG.replace("[0, 0, 0]", "[0, 0]") + "}]\n", "objects[0].pose"),
        (TABLE + "objects: [" + MUG + ", color: plaid}]\n", "objects[0].color"),
    ],
)
def test_malformed_scenes_name_file_and_field(
    pipe: Pipeline, tmp_path: Path, yaml_text: str, field: str
) -> None:
    f = tmp_path / "bad.yaml"
    f.write_text(yaml_text)
    with pytest.raises(ObjectDBError) as info:
        pipe.scene(str(f))
    assert info.value.field == field and info.value.file == str(f)


def test_between_grounds_both_references_and_every_goal_counts_as_done(pipe: Pipeline) -> None:
    from nlmanip.grounding.resolver import Grounder
    from nlmanip.relations import relation_holds

    result = pipe.ground("put the mug between the plate and the tray", "tabletop", seed=3)
    (grounded,) = result.grounding
    assert grounded is not None
    assert (grounded.active, grounded.passive, grounded.passive_2) == ("mug_1", "plate_1", "tray_1")
    assert grounded.to_json() == {"active": "mug_1", "passive": "plate_1", "passive_2": "tray_1"}
    goals = result.goals[0]
    assert goals
    g = Grounder(pipe.scene("tabletop"), pipe.spatial)
    plate, tray, mug = g.placement("plate_1"), g.placement("tray_1"), g.placement("mug_1")
    for goal in goals:
        moved = type(mug)(mug.object_id, goal.pose, mug.extent, mug.kind)
        assert relation_holds("between", moved, plate, reference_2=tray)


def test_between_an_object_and_itself_is_a_typed_error(pipe: Pipeline) -> None:
    with pytest.raises(GroundingError, match="itself"):
        pipe.ground("put the mug between the plate and the plate", "tabletop")
    with pytest.raises(GroundingError, match="itself"):
        pipe.ground("put the mug between the mug and the plate", "tabletop")


def test_between_locates_which_object_is_meant(pipe: Pipeline) -> None:
    # the kitchen's spoon (0.42, 0.14) stands between the red mug (0.42, 0.30) and the bread
    found = ids(pipe, "take the spoon between the red mug and the bread", "kitchen")
    assert found == [("spoon_1", None)]
    with pytest.raises(GroundingError, match="between"):
        pipe.ground("take the spoon between the glass and the screwdriver", "kitchen")


def test_a_measured_distance_centres_the_goals_there(pipe: Pipeline) -> None:
    result = pipe.ground("put the bottle 15 cm left of the mug", "tabletop", seed=2)
    mug = result.poses["mug_1"].position
    goals = result.goals[0]
    assert goals and result.parse.clauses[0].distance_m == 0.15
    for g in goals:  # frame origins; the judge's bounding-box centres are within a few mm
        assert abs(g.pose.position[1] - mug[1] - 0.15) < 0.04


def test_a_relative_move_grounds_the_object_as_its_own_reference(pipe: Pipeline) -> None:
    result = pipe.ground("move the mug 10 cm to the left", "tabletop", seed=2)
    assert [(g.active, g.passive) for g in result.grounding if g] == [("mug_1", "mug_1")]
    start = result.poses["mug_1"].position
    assert all(abs(g.pose.position[1] - start[1] - 0.1) < 0.04 for g in result.goals[0])
    with pytest.raises(GroundingError, match="itself"):
        pipe.ground("put the mug on the mug", "tabletop")
