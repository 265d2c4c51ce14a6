"""Answers to a grounding question, and the session choice that re-grounds the instruction."""

from __future__ import annotations

import pytest

from nlmanip.errors import AmbiguityError, GroundingError
from nlmanip.grounding.answer import Question, pick
from nlmanip.pipeline import Pipeline
from nlmanip.stages.ground import GroundingSession


@pytest.fixture(scope="module")
def pipe() -> Pipeline:
    return Pipeline()


def _question(pipe: Pipeline) -> Question:
    with pytest.raises(AmbiguityError) as raised:
        pipe.ground("take the mug", "kitchen")
    return Question.of("take the mug", raised.value)


@pytest.mark.parametrize(
    ("answer", "chosen"),
    [
        ("the red one", "mug_1"),
        ("the blue mug", "mug_2"),
        ("the left one", "mug_1"),
        ("the right one", "mug_2"),
        ("mug_2", "mug_2"),
        ("mug 1", "mug_1"),
    ],
)
def test_an_answer_picks_one_of_the_tied_objects(pipe: Pipeline, answer: str, chosen: str) -> None:
    question = _question(pipe)
    assert question.candidates == ("mug_1", "mug_2")
    assert "which mug" in question.asked
    assert pick(question, answer, pipe.scene("kitchen")) == chosen


def test_a_new_instruction_is_no_answer(pipe: Pipeline) -> None:
    assert pick(_question(pipe), "take the spoon", pipe.scene("kitchen")) is None


def test_an_answer_that_fits_neither_says_what_is_there(pipe: Pipeline) -> None:
    with pytest.raises(GroundingError, match="no green mug; here: mug_1 \\(red\\), mug_2"):
        pick(_question(pipe), "the green one", pipe.scene("kitchen"))


def test_the_session_choice_breaks_that_tie_only(pipe: Pipeline) -> None:
    session = GroundingSession()
    session.choices[frozenset({"mug_1", "mug_2"})] = "mug_2"
    grounded = pipe.ground("take the mug", "kitchen", session=session).grounding[0]
    assert grounded is not None
    assert (grounded.active, grounded.how_active) == ("mug_2", "chosen")
    # an explicit description still wins over the earlier choice
    red = pipe.ground("take the red mug", "kitchen", session=session).grounding[0]
    assert red is not None and red.active == "mug_1"
