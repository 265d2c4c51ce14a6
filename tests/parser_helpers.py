"""What the parser tests share: the clauses of a sentence as contract JSON."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from nlmanip.stages.parse import ParseResult

Parse = Callable[[str], ParseResult]


def clauses(parse: Parse, text: str) -> list[dict[str, Any]]:
    return [c.to_json() for c in parse(text).clauses]


def only(parse: Parse, text: str) -> dict[str, Any]:
    found = clauses(parse, text)
    assert len(found) == 1, found
    return found[0]
