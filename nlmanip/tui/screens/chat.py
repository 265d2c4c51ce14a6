"""The main screen: a chat of instruction cards above the prompt."""

from __future__ import annotations

import itertools
from typing import Any, ClassVar

from textual import on, work
from textual.app import ComposeResult
from textual.containers import VerticalScroll
from textual.widgets import Footer, Header, Input, Static

from nlmanip.errors import NlmanipError
from nlmanip.grounding.answer import Question, accepts, pick
from nlmanip.scene import list_scenes
from nlmanip.sessions import RESET, asked, choices_of
from nlmanip.tui.messages import (
    Asked,
    Grounded,
    RunDone,
    StageDone,
    StageError,
    StageProgress,
    ViewNote,
    WorldNote,
)
from nlmanip.tui.screens.chat_runs import PipelineRuns
from nlmanip.tui.screens.help import HelpScreen
from nlmanip.tui.screens.objects import ObjectsScreen
from nlmanip.tui.screens.plugins import PluginsScreen
from nlmanip.tui.screens.sessions import SessionsScreen
from nlmanip.tui.widgets.history_input import HistoryInput
from nlmanip.tui.widgets.instruction_card import InstructionCard

WELCOME = (
    "Type an instruction, e.g. [i]put the spray on top of the tray[/i] or "
    "[i]take the mug that is behind the plate and put it on the tray[/i]. "
    "[b]/scene NAME[/b] switches scene, [b]/reset[/b] puts everything back, "
    "[b]/view[/b] shows each run in 3-D in a browser; "
    "[b]F2[/b] objects, [b]F3[/b] plugins, [b]F4[/b] sessions, [b]F5[/b] views."
)
COMMANDS = (
    "/scene [NAME], /reset, /open SESSION, /replay SESSION, /objects, /plugins, /sessions, "
    "/view [PORT|off], /help"
)


class ChatScreen(PipelineRuns):
    """Instruction in, cards out; the pipeline runs in a worker thread (`PipelineRuns`), never
    on the UI thread."""

    BINDINGS: ClassVar = [
        ("ctrl+l", "clear", "clear"),
        ("escape", "cancel", "cancel"),
        ("f1", "help", "help"),
        ("f2", "objects", "objects"),
        ("f3", "plugins", "plugins"),
        ("f4", "sessions", "sessions"),
        ("f5", "view", "views"),
    ]

    def __init__(self, scene: str = "tabletop", execute: bool = True) -> None:
        super().__init__(scene, execute)
        self._ids = itertools.count(1)
        self.pending: Question | None = None  # "which mug?", until the person answers
        #: a replayed session's entries still to run, in order (instructions and resets)
        self.queued: list[dict[str, Any]] = []
        self.replaying: int | None = None  # the card of the replayed instruction running now

    def compose(self) -> ComposeResult:
        yield Header(show_clock=False)
        with VerticalScroll(id="chat"):
            yield Static(WELCOME, classes="welcome", markup=True)
        yield HistoryInput(placeholder="instruction…", id="prompt")
        yield Footer()

    def on_mount(self) -> None:
        self.query_one(HistoryInput).focus()
        self.app.sub_title = f"scene {self.scene_name}"

    @on(Input.Submitted, "#prompt")
    def submitted(self, event: Input.Submitted) -> None:
        text = event.value.strip()
        prompt = self.query_one(HistoryInput)
        prompt.remember(text)
        prompt.value = ""
        if not text:
            return
        if text == "?":
            self.action_help()
            return
        if text.startswith("/"):
            self.command(text)
            return
        if self.pending is not None and self.answered(self.pending, text):
            return
        self.talk.session.choices.clear()  # earlier answers were about another instruction
        self.start(text)

    def start(self, text: str, answer: str | None = None) -> int:
        card_id = next(self._ids)
        chat = self.query_one("#chat", VerticalScroll)
        chat.mount(InstructionCard(card_id, text, answer))
        chat.scroll_end(animate=False)
        self.run_parse(card_id, text)
        return card_id

    def answered(self, question: Question, text: str) -> bool:
        """Take `text` as the answer to `question` and re-run its instruction with the choice;
        False when `text` describes none of the candidates (it is a new instruction)."""
        chat = self.query_one("#chat", VerticalScroll)
        if question.rewrite is not None:  # "did you mean spray?"
            said = accepts(text)
            if said is None:
                self.pending = None
                return False
            self.pending = None
            if said:
                self.start(question.corrected(), answer=f"{question.rewrite[1]} ({text})")
            else:
                chat.mount(Static("then say it another way", classes="note"))
            return True
        try:
            chosen = pick(question, text, self.talk.scene)
        except NlmanipError as exc:  # "there is no green mug": still waiting for an answer
            chat.mount(Static(f"{text}: {exc.message}", classes="error", markup=False))
            chat.scroll_end(animate=False)
            return True
        self.pending = None
        if chosen is None:
            return False
        self.talk.session.choices[frozenset(question.candidates)] = chosen
        self.start(question.text, answer=f"{chosen} ({text})")
        return True

    def command(self, text: str) -> None:
        name, _, argument = text[1:].partition(" ")
        chat = self.query_one("#chat", VerticalScroll)
        screens = {
            "help": self.action_help,
            "objects": self.action_objects,
            "plugins": self.action_plugins,
            "sessions": self.action_sessions,
        }
        if name in screens and not argument.strip():
            screens[name]()
            return
        if name == "reset":
            self.talk.reset()
            self.pending = None
            if self.record is not None:
                self.record_reset()
            chat.mount(Static(f"the {self.scene_name} scene is back as it was", classes="note"))
        elif name == "scene" and not argument.strip():
            names = list_scenes(self.pipeline.settings.paths.objectdb)
            listed = ", ".join(f"{n} (this one)" if n == self.scene_name else n for n in names)
            chat.mount(Static(f"scenes: {listed}; /scene NAME switches", classes="note"))
        elif name == "scene":
            try:
                self.pipeline.scene(argument.strip())
            except NlmanipError as exc:
                chat.mount(Static(exc.message, classes="error", markup=False))
                return
            self.scene_name, self._talk, self.record = argument.strip(), None, None
            self.pending = None
            self.app.sub_title = f"scene {self.scene_name}"
            chat.mount(Static(f"now in the {self.scene_name} scene", classes="note"))
        elif name == "open" and argument.strip():
            self.reopen(argument.strip())
        elif name == "replay" and argument.strip():
            self.replay(argument.strip())
        elif name == "view":
            self.view_command(argument.strip())
        else:
            chat.mount(
                Static(
                    f"unknown command {text!r}; commands: {COMMANDS}",
                    classes="error",
                    markup=False,
                )
            )
        chat.scroll_end(animate=False)

    def view_command(self, argument: str) -> None:
        """`/view` starts the viewer (or repeats its URL), `/view PORT` on that port,
        `/view off` closes it."""
        if argument == "off":
            self.stop_viewer()
        elif argument and not argument.isdigit():
            self.note(f"/view takes a port number or 'off', not {argument!r}", error=True)
        else:
            self.note("starting the 3-D viewer…")
            self.start_viewer(int(argument) if argument else None)

    @work(thread=True, group="viewer", exclusive=True)
    def start_viewer(self, port: int | None) -> None:
        try:
            url = self.viewer.start(port)
        except NlmanipError as exc:
            self.post_message(ViewNote(f"no viewer: {exc.message}", error=True))
            return
        except Exception as exc:  # a viewer plugin's bug must not take the app down
            self.post_message(ViewNote(f"no viewer: {exc!r}", error=True))
            return
        self.post_message(ViewNote(f"3-D views at {url} — each instruction now updates them"))
        talk = self.talk
        try:
            self.viewer.draw(talk.scene, talk.robot.arm_q_rad if talk.robot else None)
        except Exception as exc:  # the views serve the person: a failed draw is only said
            said = exc.message if isinstance(exc, NlmanipError) else repr(exc)
            self.post_message(ViewNote(f"the scene was not drawn: {said}", error=True))

    @work(thread=True, group="viewer", exclusive=True)
    def stop_viewer(self) -> None:
        closed = self.viewer.stop()
        self.post_message(ViewNote("the 3-D viewer is closed" if closed else "no viewer runs"))

    def note(self, text: str, error: bool = False) -> None:
        chat = self.query_one("#chat", VerticalScroll)
        chat.mount(Static(text, classes="error" if error else "note", markup=False))
        chat.scroll_end(animate=False)

    def on_view_note(self, message: ViewNote) -> None:
        self.note(message.text, message.error)

    def on_world_note(self, message: WorldNote) -> None:
        self.note(message.text, False)

    def action_view(self) -> None:
        self.view_command("off" if self.viewer.running else "")

    def reopen(self, session_id: str) -> None:
        """Show a recorded session's instructions and outcomes (no planning)."""
        from nlmanip.sessions import open_session, said

        chat = self.query_one("#chat", VerticalScroll)
        try:
            record = open_session(self.pipeline.settings.paths.sessions, session_id)
        except NlmanipError as exc:
            chat.mount(Static(exc.message, classes="error", markup=False))
            return
        chat.mount(Static(f"session {record.id} ({record.scene})", classes="note"))
        for entry in record.entries():
            chat.mount(
                Static(
                    f"{entry['index']}. {entry['text']}  →  {said(entry)}",
                    classes="replayed",
                    markup=False,
                )
            )
        chat.scroll_end(animate=False)

    def replay(self, session_id: str) -> None:
        """Run a recorded session's instructions again, one after the other, as new cards in
        a fresh world of its scene (the held object and "it" carry over as they did)."""
        from nlmanip.sessions import open_session

        chat = self.query_one("#chat", VerticalScroll)
        try:
            record = open_session(self.pipeline.settings.paths.sessions, session_id)
            # a run that stopped to ask is replayed by the re-run that had the answer
            entries = [e for e in record.entries() if not asked(e)]
            texts = [e for e in entries if not e.get("event")]
        except NlmanipError as exc:
            chat.mount(Static(exc.message, classes="error", markup=False))
            return
        self.scene_name, self._talk, self.record, self.pending = record.scene, None, None, None
        chat.mount(
            Static(
                f"replaying session {record.id}: {len(texts)} "
                f"instruction{'s' if len(texts) != 1 else ''} in the "
                f"{record.scene} scene, from the start",
                classes="note",
            )
        )
        self.queued, self.replaying = entries, None
        self.next_queued()

    def next_queued(self, finished: int | None = None) -> None:
        """Start the next instruction of a replay once card `finished` — the one running —
        is done (a card may report twice: an unrecorded session, then its outcome), with the
        answers it was recorded with; a recorded `/reset` puts the world back first."""
        if finished != self.replaying:
            return
        while self.queued and self.queued[0].get("event") == RESET:
            self.queued.pop(0)
            self.talk.reset()
            chat = self.query_one("#chat", VerticalScroll)
            chat.mount(Static(f"the {self.scene_name} scene is back as it was", classes="note"))
        if not self.queued:
            self.replaying = None
            return
        entry = self.queued.pop(0)
        self.talk.session.choices.clear()
        self.talk.session.choices.update(choices_of(entry))
        self.replaying = self.start(str(entry["text"]))

    def record_reset(self) -> None:
        """Put the reset in the session, so its replay resets there too."""
        assert self.record is not None
        try:
            self.record.append_reset()
        except OSError as exc:
            chat = self.query_one("#chat", VerticalScroll)
            chat.mount(Static(f"the reset was not recorded: {exc}", classes="error"))

    def action_help(self) -> None:
        self.app.push_screen(HelpScreen())

    def action_objects(self) -> None:
        self.app.push_screen(ObjectsScreen(self.pipeline))

    def action_plugins(self) -> None:
        self.app.push_screen(PluginsScreen(self.pipeline))

    def action_sessions(self) -> None:
        def reopen(choice: tuple[str, bool] | None) -> None:
            if choice is not None:
                session_id, again = choice
                self.replay(session_id) if again else self.reopen(session_id)

        self.app.push_screen(SessionsScreen(self.pipeline.settings.paths.sessions), reopen)

    def _card(self, card_id: int) -> InstructionCard | None:
        """The card a worker's message is for; None once Ctrl+L has cleared it (its run goes
        on in the background and what it reports is dropped)."""
        found = self.query(f"#card-{card_id}")
        return found.first(InstructionCard) if found else None

    def on_asked(self, message: Asked) -> None:
        card = self._card(message.card_id)
        if card is None:
            return
        card.ask(message.question)
        self.pending = message.question
        if self.queued:  # a replay waits for nobody: the question ends it
            left = len(self.queued)
            not_run = f"{left} instruction{'s' if left != 1 else ''} not run"
            self.note(f"replay stopped: {not_run}", error=True)
            self.queued, self.replaying = [], None
        self.query_one("#chat", VerticalScroll).scroll_end(animate=False)

    def on_grounded(self, message: Grounded) -> None:
        card = self._card(message.card_id)
        if card is not None:
            card.show_grounding(message.result, message.elapsed_s)
            card.busy = False
        self.query_one("#chat", VerticalScroll).scroll_end(animate=False)
        self.next_queued(message.card_id)

    def on_stage_progress(self, message: StageProgress) -> None:
        card = self._card(message.card_id)
        if card is not None:
            card.progress(message.stage, message.output)
            self.query_one("#chat", VerticalScroll).scroll_end(animate=False)

    def on_run_done(self, message: RunDone) -> None:
        card = self._card(message.card_id)
        if card is not None:
            card.show_run(message.result)
        self.query_one("#chat", VerticalScroll).scroll_end(animate=False)
        self.next_queued(message.card_id)

    def action_cancel(self) -> None:
        """Stop a running plan: the planner's worker process is stopped, the card says so."""
        running = [w for w in self.workers if w.group == "pipeline" and w.is_running]
        if not running:
            if self.pending is not None:  # Escape also withdraws an unanswered question
                self.pending = None
                self.query_one("#chat", VerticalScroll).mount(
                    Static("question dropped; type a new instruction", classes="note")
                )
            return
        # the run stops where it is — planning or physics — and its card says so when its
        # result comes back (one line: "PlanningCancelled" or "ExecutionCancelled")
        self.pipeline.cancel()
        self.queued, self.replaying = [], None  # Escape stops a replay too

    def on_stage_done(self, message: StageDone) -> None:
        card = self._card(message.card_id)
        if card is None:
            return
        card.show_parse(message.output, message.elapsed_s)
        if self.execute and message.output.clauses:
            card.planning()
        self.query_one("#chat", VerticalScroll).scroll_end(animate=False)

    def on_stage_error(self, message: StageError) -> None:
        card = self._card(message.card_id)
        if card is not None:
            card.show_error(message.error_type, message.message)
        self.query_one("#chat", VerticalScroll).scroll_end(animate=False)
        self.next_queued(message.card_id)

    def action_clear(self) -> None:
        for card in self.query(InstructionCard):
            card.remove()
