"""Scoring a parser against gold clauses (`shared/eval` schema): `nlmanip eval parse FILE`.

Clauses are compared position by position (gold clause i with predicted clause i, as both list
actions in the order they happen). A field counts as right when it equals the gold value; a gold
clause without a predicted partner counts wrong in every field. A record is exact when it has as
many clauses as the gold and every clause matches in every scored field.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from nlmanip.config import Settings
from nlmanip.errors import NlmanipError

#: Scored fields: the contract's clause fields a parser must get right.
FIELDS = (
    "action",
    "category",
    "active",
    "passive",
    "passive_2",
    "relation",
    "relation_role",
    "active_locate",
)
#: Optional clause fields, scored only in the gold clauses that state them (a corpus written
#: before a field existed says nothing about it): reported apart, not in a record's exactness.
STATED_FIELDS = ("active_attributes", "passive_attributes", "recipient", "quantity", "distance_m")


@dataclass(frozen=True)
class GoldRecord:
    id: str
    text: str
    clauses: tuple[Mapping[str, Any], ...]
    uncertain: bool = False


@dataclass
class Score:
    """Per-field accuracy and the record-exact rate over a set of records."""

    records: int = 0
    exact: int = 0
    clauses: int = 0
    right: dict[str, int] = field(default_factory=lambda: dict.fromkeys(FIELDS + STATED_FIELDS, 0))
    #: how many gold clauses state each of `STATED_FIELDS`
    stated: dict[str, int] = field(default_factory=lambda: dict.fromkeys(STATED_FIELDS, 0))
    misses: list[dict[str, Any]] = field(default_factory=list)

    def accuracy(self, name: str) -> float:
        total = self.stated.get(name, self.clauses)
        return self.right[name] / total if total else 0.0

    @property
    def exact_rate(self) -> float:
        return self.exact / self.records if self.records else 0.0

    def to_json(self) -> dict[str, Any]:
        return {
            "records": self.records,
            "clauses": self.clauses,
            "accuracy": {f: round(self.accuracy(f), 4) for f in FIELDS},
            # optional fields: accuracy over the gold clauses that state them, and how many
            "stated": {
                f: {"clauses": self.stated[f], "accuracy": round(self.accuracy(f), 4)}
                for f in STATED_FIELDS
                if self.stated[f]
            },
            "record_exact": round(self.exact_rate, 4),
        }


def load_gold(path: Path) -> list[GoldRecord]:
    records = []
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, ValueError) as exc:  # ValueError: not UTF-8, or a NUL in the path
        raise NlmanipError(f"cannot read the gold file {path}: {exc}") from exc
    for number, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        try:
            raw = json.loads(line)
            if not isinstance(raw, dict) or not all(isinstance(c, dict) for c in raw["clauses"]):
                raise TypeError("a record is an object whose clauses are objects")
            records.append(
                GoldRecord(
                    id=str(raw.get("id", number)),
                    text=str(raw["text"]),
                    clauses=tuple(raw["clauses"]),
                    uncertain=bool(raw.get("uncertain", False)),
                )
            )
        except (ValueError, KeyError, TypeError) as exc:
            raise NlmanipError(f"{path}:{number}: not a gold record ({exc})") from exc
    return records


def _value(clause: Mapping[str, Any], name: str) -> Any:
    value = clause.get(name)
    if name.endswith("_attributes"):
        return tuple(value or ())  # [] and absent say the same: no attributes
    if name == "active_locate" and value is not None:
        return (value.get("relation"), value.get("passive"), value.get("passive_2"))
    return value


def parse_texts(
    texts: Sequence[str], settings: Settings
) -> list[list[dict[str, Any]] | NlmanipError]:
    """Each text's clauses (contract JSON) or its typed error, parsed in one pipeline of
    `settings`: the body of a Ray task too, so it takes only what pickles."""
    from nlmanip.pipeline import Pipeline

    pipe = Pipeline(settings)
    out: list[list[dict[str, Any]] | NlmanipError] = []
    for text in texts:
        try:
            out.append([c.to_json() for c in pipe.parse(text).clauses])
        except NlmanipError as exc:
            out.append(exc)
    return out


def score_records(
    records: Iterable[GoldRecord], parse: Callable[[str], list[dict[str, Any]]]
) -> tuple[Score, Score]:
    """Scores (all records, records not marked uncertain) of `parse` on `records`."""
    every, certain = Score(), Score()
    for record in records:
        try:
            predicted = parse(record.text)
            error = None
        except NlmanipError as exc:
            predicted, error = [], exc.to_json()
        targets = (every,) if record.uncertain else (every, certain)
        exact = len(predicted) == len(record.clauses)
        wrong: list[str] = []
        for i, gold in enumerate(record.clauses):
            mine = predicted[i] if i < len(predicted) else {}
            for name in FIELDS + tuple(n for n in STATED_FIELDS if n in gold):
                ok = bool(mine) and _value(mine, name) == _value(gold, name)
                if name in FIELDS:  # exactness keeps its meaning across corpora and time
                    exact &= ok
                if not ok:
                    wrong.append(f"{i}.{name}")
                for score in targets:
                    score.right[name] += ok
                    if name in score.stated:
                        score.stated[name] += 1
        for score in targets:
            score.records += 1
            score.clauses += len(record.clauses)
            score.exact += exact
            if not exact:
                score.misses.append(
                    {"id": record.id, "text": record.text, "wrong": wrong, "error": error}
                )
    return every, certain
