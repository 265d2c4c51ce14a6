"""The shared gold corpora as regression tests, with the issue's thresholds."""

from __future__ import annotations

from collections.abc import Callable

from eval_paths import EVAL

from nlmanip.evaluation import load_gold, score_records
from nlmanip.stages.parse import ParseResult


def _score(parse: Callable[[str], ParseResult], name: str):  # type: ignore[no-untyped-def]
    records = load_gold(EVAL / name)
    return score_records(records, lambda t: [c.to_json() for c in parse(t).clauses])


def test_every_paper_instruction_is_exact(parse: Callable[[str], ParseResult]) -> None:
    every, _ = _score(parse, "paper_instructions.jsonl")
    assert every.records == 15
    assert every.misses == []


def test_external_commands_meet_the_thresholds(parse: Callable[[str], ParseResult]) -> None:
    _, certain = _score(parse, "dev_external.jsonl")
    assert certain.records >= 30
    assert certain.accuracy("category") >= 0.90
    assert certain.accuracy("active") >= 0.90
    assert certain.accuracy("relation") >= 0.85
    assert certain.exact_rate >= 0.80, certain.misses


def test_own_regression_set_stays_exact(parse: Callable[[str], ParseResult]) -> None:
    every, _ = _score(parse, "dev_own.jsonl")
    assert every.records == 145
    assert every.exact_rate >= 0.97, every.misses
