"""The shared gold corpora as regression tests: today's level, less a one-record margin."""

from __future__ import annotations

from collections.abc import Callable

from eval_paths import EVAL

from nlmanip.evaluation import FIELDS, load_gold, score_records
from nlmanip.stages.parse import ParseResult


def _score(parse: Callable[[str], ParseResult], name: str):  # type: ignore[no-untyped-def]
    records = load_gold(EVAL / name)
    return score_records(records, lambda t: [c.to_json() for c in parse(t).clauses])


def test_every_paper_instruction_is_exact(parse: Callable[[str], ParseResult]) -> None:
    every, _ = _score(parse, "paper_instructions.jsonl")
    assert every.records == 15
    assert every.misses == []


def test_external_commands_stay_at_todays_level(parse: Callable[[str], ParseResult]) -> None:
    """49 of the 50 exact (every certain one): one more miss is allowed, not a regression."""
    every, certain = _score(parse, "dev_external.jsonl")
    assert every.records == 50 and certain.records == 32
    assert every.exact_rate >= 0.96, every.misses
    for name in FIELDS:
        assert every.accuracy(name) >= 0.96, (name, every.misses)
    assert certain.exact_rate >= 31 / 32, certain.misses


def test_own_regression_set_stays_exact(parse: Callable[[str], ParseResult]) -> None:
    every, _ = _score(parse, "dev_own.jsonl")
    assert every.records == 145
    assert every.exact_rate >= 0.97, every.misses


def test_the_blind_batch_stays_at_todays_level(parse: Callable[[str], ParseResult]) -> None:
    """209 commands from public corpora (HuRIC, CALVIN, GPSR, LIBERO, VoxPoser, PRAC, Code as
    Policies) annotated before the parser saw them; frozen here at today's level less two
    records (README in tests/data/eval)."""
    every, certain = _score(parse, "blind_commands.jsonl")
    assert every.records == 209 and certain.records == 158
    assert every.exact >= 159 - 2, every.misses
    assert certain.exact >= 139 - 2, certain.misses
