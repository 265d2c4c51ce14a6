"""The objects screen and the annotation review, on a copy of the knife."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import yaml
from rich.text import Text
from textual.widgets import DataTable, Input, Static

from nlmanip.objectdb.ply import LABEL_A, read_ply
from nlmanip.pipeline import Pipeline
from nlmanip.tui.app import NlmanipApp
from nlmanip.tui.screens.objects import ObjectsScreen
from nlmanip.tui.screens.review import ReviewScreen
from nlmanip.tui.widgets.area_labels import AREA_STYLES


async def _settle(pilot) -> None:  # type: ignore[no-untyped-def]
    await pilot.pause()  # let the new screen mount and start its worker first
    await pilot.app.workers.wait_for_complete()
    await pilot.pause()


def _label(table: DataTable[object], row: int, column: int) -> Text:
    cell = table.get_row_at(row)[column]
    assert isinstance(cell, Text)
    return cell


async def test_relabel_and_accept_write_labels_and_validation_to_disk(
    objectdb: Path, db_pipeline: Pipeline
) -> None:
    db = objectdb
    app = NlmanipApp(db_pipeline, execute=False)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("f2")
        objects = app.screen
        assert isinstance(objects, ObjectsScreen)
        table = objects.query_one("#objects", DataTable)
        assert [table.get_row_at(i)[0] for i in range(table.row_count)] == ["knife", "spoon"]
        assert table.get_row("knife")[6] == "no"
        await pilot.press("enter")
        await _settle(pilot)
        review = app.screen
        assert isinstance(review, ReviewScreen)
        segments = review.query_one("#segments", DataTable)
        assert segments.row_count == 2
        assert _label(segments, 0, 2).plain.strip() == "F"
        assert str(_label(segments, 0, 2).style) == AREA_STYLES["F"]  # Fig. 7: F grey

        await pilot.press("a")
        relabelled = _label(segments, 0, 2)
        assert relabelled.plain.strip() == "A" and str(relabelled.style) == AREA_STYLES["A"]
        assert _label(segments, 0, 1).plain.strip() == "F", "the proposal column stays as proposed"
        cloud_before = read_ply(db / "knife" / "cloud.ply")
        assert not (cloud_before.labels == LABEL_A).any(), "nothing is written before accepting"

        review.query_one("#by", Input).value = "tui tester"
        await pilot.press("v")
        await pilot.pause()
        assert "accepted" in str(review.query_one("#message", Static).render())

        cloud = read_ply(db / "knife" / "cloud.ply")
        stored = json.loads((db / "knife" / "segments.json").read_text())
        segment_of_point = np.asarray(stored["segment_of_point"])
        assert (cloud.labels[segment_of_point == 0] == LABEL_A).all()
        labels = yaml.safe_load((db / "knife" / "object.yaml").read_text())["labels"]
        assert labels["validated"] is True
        assert labels["validated_by"] == "tui tester"
        assert labels["source"] == "manual"

        await pilot.press("escape")
        await pilot.pause()
        assert app.screen is objects
        row = table.get_row("knife")
        assert row[6:8] == ["yes", "tui tester"]
        assert int(row[3]) == int((segment_of_point == 0).sum())  # A points now counted


async def test_an_object_without_a_proposal_is_clustered_then_errors_are_plain(
    objectdb: Path, db_pipeline: Pipeline
) -> None:
    db = objectdb
    (db / "knife" / "segments.json").unlink()
    app = NlmanipApp(db_pipeline, execute=False)
    async with app.run_test(size=(120, 40)) as pilot:
        app.push_screen(ReviewScreen(app.pipeline, "knife"))
        await _settle(pilot)
        assert (db / "knife" / "segments.json").is_file(), "the review did not propose"
        review = app.screen
        assert review.query_one("#segments", DataTable).row_count >= 1
        review.query_one("#by", Input).value = "  "
        await pilot.press("v")
        await pilot.pause()
        message = review.query_one("#message", Static)
        assert "say who validated the labels" in str(message.render())
        assert message.has_class("error")
        assert "Traceback" not in str(message.render())
        labels = yaml.safe_load((db / "knife" / "object.yaml").read_text())["labels"]
        assert labels["validated"] is False


async def test_relabelling_writes_nothing_until_accepted_and_escape_asks_first(
    objectdb: Path, db_pipeline: Pipeline
) -> None:
    segments_file = objectdb / "knife" / "segments.json"
    app = NlmanipApp(db_pipeline, execute=False)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("f2")
        objects = app.screen
        await pilot.press("enter")
        await _settle(pilot)
        review = app.screen
        assert isinstance(review, ReviewScreen)
        before = segments_file.read_bytes()
        mode = segments_file.stat().st_mode
        await pilot.press("a")
        assert segments_file.read_bytes() == before, "a relabel wrote segments.json"
        await pilot.press("escape")
        await pilot.pause()
        assert app.screen is review, "Escape with changes not accepted left at once"
        assert "d discards" in str(review.query_one("#message", Static).render())
        await pilot.press("d")
        await _settle(pilot)
        segments = review.query_one("#segments", DataTable)
        assert _label(segments, 0, 2).plain.strip() == "F", "discard kept the change"
        await pilot.press("a", "escape", "escape")
        await pilot.pause()
        assert app.screen is objects
        assert segments_file.read_bytes() == before and segments_file.stat().st_mode == mode
