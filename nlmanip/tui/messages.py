"""Messages the pipeline worker posts to the UI thread (dataclasses, as posting does)."""

from __future__ import annotations

from dataclasses import dataclass

from textual.message import Message

from nlmanip.stages.parse import ParseResult


@dataclass
class StageDone(Message):
    """Stage `stage` of card `card_id` finished after `elapsed_s` with `output`."""

    card_id: int
    stage: str
    output: ParseResult
    elapsed_s: float


@dataclass
class StageError(Message):
    """Stage `stage` of card `card_id` ended with a typed error, said in plain words."""

    card_id: int
    stage: str
    error_type: str
    message: str
