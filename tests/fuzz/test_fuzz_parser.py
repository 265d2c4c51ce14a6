"""Fuzzing every registered parser through the pipeline's parse stage: arbitrary unicode, long
and near-sentence input give canonical clauses or a `ParseError`, never a `StageFailed` (which
is how a parser's bug surfaces) and never an untyped exception."""

from __future__ import annotations

import pytest
from budget import budget, typed
from hypothesis import given
from hypothesis import strategies as st

from nlmanip.errors import NlmanipError, ParseError
from nlmanip.pipeline import Pipeline
from nlmanip.stages.parse import CATEGORIES, RELATIONS, ParseResult

PARSERS = Pipeline().registry.names("parser")
WORDS = (
    "put take pick up use turn on the a an it them mug mugs tray spray bottle drill knife bread "
    "on top of in into inside left right of behind in front near next to far from under above "
    "below that is which and then after before please with from cut stir clean pour ,"
).split()
unicode_text = st.text(
    st.characters(codec="utf-8", exclude_categories=("Cs",)), min_size=0, max_size=200
)
near_sentences = st.lists(st.sampled_from(WORDS), max_size=40).map(" ".join)
long_text = st.one_of(
    st.text(min_size=400, max_size=4000),
    st.lists(st.sampled_from(WORDS), min_size=61, max_size=300).map(" ".join),
)
mixed = st.lists(st.one_of(st.sampled_from(WORDS), st.text(max_size=6)), max_size=20).map(" ".join)


@pytest.fixture(scope="module", params=PARSERS)
def pipeline(request: pytest.FixtureRequest) -> Pipeline:
    pipe = Pipeline()
    pipe.settings = pipe.settings.with_components(parser=request.param)
    return pipe


def _parse(pipe: Pipeline, text: str) -> None:
    try:
        result = pipe.parse(text)
    except NlmanipError as exc:
        assert typed(exc), exc.message
        assert isinstance(exc, ParseError), f"{type(exc).__name__}: {exc.message}"
        return
    assert isinstance(result, ParseResult) and result.text == text
    for clause in result.clauses:
        assert clause.category in CATEGORIES
        assert clause.relation is None or clause.relation in RELATIONS


@budget(300)
@given(unicode_text)
def test_arbitrary_unicode(pipeline: Pipeline, text: str) -> None:
    _parse(pipeline, text)


@budget(200)
@given(near_sentences)
def test_near_sentences(pipeline: Pipeline, text: str) -> None:
    _parse(pipeline, text)


@budget(60)
@given(long_text)
def test_long_input_is_refused_quickly(pipeline: Pipeline, text: str) -> None:
    _parse(pipeline, text)


@budget(150)
@given(mixed)
def test_words_mixed_with_junk(pipeline: Pipeline, text: str) -> None:
    _parse(pipeline, text)
