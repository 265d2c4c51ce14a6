"""The objects screen: every object of the database, its kind, points and validation."""

from __future__ import annotations

from typing import ClassVar

from textual import on
from textual.app import ComposeResult
from textual.screen import Screen
from textual.widgets import DataTable, Footer, Header, Static

from nlmanip.errors import NlmanipError
from nlmanip.objectdb.summary import summarise
from nlmanip.pipeline import Pipeline
from nlmanip.tui.screens.review import ReviewScreen

COLUMNS = ("name", "kind", "points", "A", "E", "F", "validated", "by", "at")


class ObjectsScreen(Screen[None]):
    """Enter on an object opens its annotation review; coming back shows what was accepted."""

    BINDINGS: ClassVar = [("escape", "app.pop_screen", "back")]

    def __init__(self, pipeline: Pipeline) -> None:
        super().__init__()
        self.pipeline = pipeline

    def compose(self) -> ComposeResult:
        yield Header(show_clock=False)
        yield Static("objects of the database — Enter reviews an object's labels", classes="note")
        yield DataTable(id="objects", cursor_type="row", zebra_stripes=True)
        yield Static("", id="message")
        yield Footer()

    def on_mount(self) -> None:
        self.query_one("#objects", DataTable).add_columns(*COLUMNS)

    def on_screen_resume(self) -> None:
        # shown first, or back from a review that may have written labels: read the database
        self.fill()

    def fill(self) -> None:
        table: DataTable[str] = self.query_one("#objects", DataTable)
        cursor = table.cursor_row
        table.clear()
        try:
            entries = list(self.pipeline.catalog)
        except NlmanipError as exc:
            self.query_one("#message", Static).update(exc.message)
            return
        for entry in entries:
            row = summarise(entry)
            status = entry.labels
            table.add_row(
                entry.name,
                entry.kind,
                str(row["points"]),
                *(str(row["labels"][k]) for k in ("A", "E", "F")),
                "yes" if row["validated"] else "no",
                (status.validated_by or "") if status else "",
                (status.validated_at or "") if status else "",
                key=entry.name,
            )
        if table.row_count:
            table.move_cursor(row=min(cursor, table.row_count - 1))

    @on(DataTable.RowSelected, "#objects")
    def review(self, event: DataTable.RowSelected) -> None:
        name = event.row_key.value
        if name is not None:
            self.app.push_screen(ReviewScreen(self.pipeline, name))
