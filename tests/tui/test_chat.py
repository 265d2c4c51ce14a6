"""The chat screen, driven by Textual's Pilot against the real pipeline."""

from __future__ import annotations

import pytest
from textual.widgets import Collapsible, DataTable, Static

from nlmanip.pipeline import Pipeline
from nlmanip.tui.app import NlmanipApp
from nlmanip.tui.widgets.history_input import HistoryInput
from nlmanip.tui.widgets.instruction_card import InstructionCard


async def _say(pilot, text: str) -> None:  # type: ignore[no-untyped-def]
    prompt = pilot.app.screen.query_one(HistoryInput)
    prompt.value = text
    await pilot.press("enter")
    await pilot.app.workers.wait_for_complete()
    await pilot.pause()


@pytest.fixture(scope="module")
def pipeline() -> Pipeline:
    return Pipeline()


async def test_an_instruction_becomes_a_card_with_tree_and_clauses(pipeline: Pipeline) -> None:
    app = NlmanipApp(pipeline)
    async with app.run_test(size=(120, 40)) as pilot:
        await _say(pilot, "Take the mug that is behind the plate and put it on the tray")
        card = app.screen.query_one(InstructionCard)
        table = card.query_one(DataTable)
        assert table.row_count == 2
        assert list(table.get_row_at(1))[:6] == [
            "put",
            "pick_and_place",
            "mug",
            "tray",
            "on",
            "goal",
        ]
        assert list(table.get_row_at(0))[-1] == "behind plate"
        assert card.query_one(Collapsible).title == "parse tree"


async def test_bad_input_shows_a_plain_error_not_a_traceback(pipeline: Pipeline) -> None:
    app = NlmanipApp(pipeline)
    async with app.run_test() as pilot:
        await _say(pilot, "the red cup")
        errors = app.screen.query(".error")
        assert len(errors) == 1
        shown = str(errors.first(Static).render())
        assert "NoActionFound" in shown and "say what to do" in shown and "Traceback" not in shown


async def test_history_walks_back_with_up_and_down(pipeline: Pipeline) -> None:
    app = NlmanipApp(pipeline)
    async with app.run_test() as pilot:
        await _say(pilot, "take the spray")
        await _say(pilot, "use the drill")
        prompt = app.screen.query_one(HistoryInput)
        await pilot.press("up")
        assert prompt.value == "use the drill"
        await pilot.press("up")
        assert prompt.value == "take the spray"
        await pilot.press("down", "down")
        assert prompt.value == ""
        assert len(app.screen.query(InstructionCard)) == 2
