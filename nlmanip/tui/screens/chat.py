"""The main screen: a chat of instruction cards above the prompt."""

from __future__ import annotations

import itertools
import time
from typing import ClassVar

from textual import on, work
from textual.app import ComposeResult
from textual.containers import VerticalScroll
from textual.screen import Screen
from textual.widgets import Footer, Header, Input, Static

from nlmanip.errors import NlmanipError
from nlmanip.tui.messages import StageDone, StageError
from nlmanip.tui.widgets.history_input import HistoryInput
from nlmanip.tui.widgets.instruction_card import InstructionCard

WELCOME = (
    "Type an instruction, e.g. [i]put the spray on top of the tray[/i] or "
    "[i]take the mug that is behind the plate and put it on the tray[/i]."
)


class ChatScreen(Screen[None]):
    """Instruction in, cards out; the pipeline runs in a worker thread, never on the UI thread."""

    BINDINGS: ClassVar = [("ctrl+l", "clear", "clear")]

    def __init__(self) -> None:
        super().__init__()
        self._ids = itertools.count(1)

    def compose(self) -> ComposeResult:
        yield Header(show_clock=False)
        with VerticalScroll(id="chat"):
            yield Static(WELCOME, classes="welcome", markup=True)
        yield HistoryInput(placeholder="instruction…", id="prompt")
        yield Footer()

    def on_mount(self) -> None:
        self.query_one(HistoryInput).focus()

    @on(Input.Submitted, "#prompt")
    def submitted(self, event: Input.Submitted) -> None:
        text = event.value.strip()
        prompt = self.query_one(HistoryInput)
        prompt.remember(text)
        prompt.value = ""
        if not text:
            return
        card_id = next(self._ids)
        chat = self.query_one("#chat", VerticalScroll)
        chat.mount(InstructionCard(card_id, text))
        chat.scroll_end(animate=False)
        self.run_parse(card_id, text)

    @work(thread=True, group="pipeline")
    def run_parse(self, card_id: int, text: str) -> None:
        pipeline = self.app.pipeline  # type: ignore[attr-defined]
        start = time.perf_counter()
        try:
            result = pipeline.parse(text)
        except NlmanipError as exc:
            self.post_message(StageError(card_id, "parse", type(exc).__name__, exc.message))
            return
        except Exception as exc:  # a plugin bug must not take the app down
            self.post_message(StageError(card_id, "parse", "internal error", repr(exc)))
            return
        self.post_message(StageDone(card_id, "parse", result, time.perf_counter() - start))

    def on_stage_done(self, message: StageDone) -> None:
        card = self.query_one(f"#card-{message.card_id}", InstructionCard)
        card.show_parse(message.output, message.elapsed_s)
        self.query_one("#chat", VerticalScroll).scroll_end(animate=False)

    def on_stage_error(self, message: StageError) -> None:
        card = self.query_one(f"#card-{message.card_id}", InstructionCard)
        card.show_error(message.error_type, message.message)
        self.query_one("#chat", VerticalScroll).scroll_end(animate=False)

    def action_clear(self) -> None:
        for card in self.query(InstructionCard):
            card.remove()
