"""The parser interface contract, run against every registered parser.

Types, canonical values, determinism and typed errors — not the built-in's quality thresholds,
so a third party's simple parser passes the same test as the NLTK one.
"""

from __future__ import annotations

import contextlib

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from nlmanip.errors import NlmanipError
from nlmanip.pipeline import Pipeline
from nlmanip.stages.parse import CATEGORIES, RELATION_ROLES, RELATIONS, Parser, ParseResult

_PIPELINE = Pipeline()
PARSERS = _PIPELINE.registry.names("parser")


@pytest.fixture(scope="module", params=PARSERS)
def parser(request: pytest.FixtureRequest) -> Parser:
    pipe = Pipeline()
    pipe.settings = pipe.settings.with_components(parser=request.param)
    return pipe.parser


def _check(result: ParseResult, text: str) -> None:
    assert isinstance(result, ParseResult) and result.text == text
    for clause in result.clauses:
        data = clause.to_json()
        assert data["category"] in CATEGORIES
        assert data["relation"] is None or data["relation"] in RELATIONS
        assert data["relation_role"] is None or data["relation_role"] in RELATION_ROLES
        assert isinstance(data["action"], str) and data["action"] == data["action"].lower()
        for key in ("active", "passive"):
            assert data[key] is None or (
                isinstance(data[key], str) and data[key] == data[key].lower()
            )


def test_there_is_at_least_the_builtin_parser() -> None:
    assert "nltk" in PARSERS


@pytest.mark.parametrize(
    "text", ["take the spray", "put the spray on top of the tray", "use the drill", "cut the bread"]
)
def test_well_formed_instructions_give_canonical_clauses(parser: Parser, text: str) -> None:
    result = parser.parse(text)
    _check(result, text)
    assert result.clauses


def test_parsing_is_deterministic(parser: Parser) -> None:
    text = "take the mug that is behind the plate and put it on the tray"
    assert parser.parse(text) == parser.parse(text)


@pytest.mark.parametrize("junk", ["", "   ", "?!", "🙂", "x" * 3000, "the " * 100, "\x00\x01"])
def test_junk_gives_a_typed_error_or_a_valid_result(parser: Parser, junk: str) -> None:
    try:
        _check(parser.parse(junk), junk)
    except NlmanipError as exc:
        assert exc.to_json()["message"]


@settings(
    max_examples=300, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    st.one_of(
        st.text(max_size=120),
        st.lists(
            st.sampled_from(
                "put take the a mug tray on in it and then to of left right that is behind "
                "please use drill cut bread with from near , . red spray bottle up".split()
            ),
            max_size=30,
        ).map(" ".join),
    )
)
def test_fuzz_never_raises_an_untyped_exception(parser: Parser, text: str) -> None:
    with contextlib.suppress(NlmanipError):
        _check(parser.parse(text), text)
