"""One instruction in the chat: its text, then the stages' outputs as they arrive."""

from __future__ import annotations

import re

from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical
from textual.widgets import Collapsible, DataTable, ProgressBar, Static

from nlmanip.grounding.answer import Question
from nlmanip.instruction import InstructionResult
from nlmanip.stages.ground import GroundResult
from nlmanip.stages.outcome import where_it_ended
from nlmanip.stages.parse import ParseResult, indented_tree
from nlmanip.stages.simulate import PhysicsProgress

CLAUSE_COLUMNS = ("action", "category", "active", "passive", "relation", "role", "located by")


class InstructionCard(Vertical):
    """A card that fills in: parse tree (collapsible), clause table, timings, outcome."""

    def __init__(self, card_id: int, text: str, answer: str | None = None) -> None:
        super().__init__(id=f"card-{card_id}", classes="card")
        self.text = text
        self.answer = answer  # the person's answer to the question this card re-runs after
        self.busy = True
        self._grounded = False  # the objects line is on the card already
        self._physics: tuple[Static, ProgressBar] | None = None  # the running attempt's

    def compose(self) -> ComposeResult:
        said = Text.assemble(("you", "bold"), "  ", shortened(self.text))
        yield Static(said, classes="said")
        if self.answer is not None:
            yield Static(f"with {self.answer}", classes="answer", markup=False)
        yield Static("parsing…", classes="status")

    def show_parse(self, result: ParseResult, elapsed_s: float) -> None:
        self.query_one(".status", Static).update(f"parse  {elapsed_s * 1000:.1f} ms")
        tree = Collapsible(
            Static(shortened(indented_tree(result.tree)), classes="tree"), title="parse tree"
        )
        table: DataTable[str] = DataTable(classes="clauses", show_cursor=False)
        table.add_columns(*CLAUSE_COLUMNS)
        for clause in result.clauses:
            located = (
                f"{clause.active_locate.relation} {clause.active_locate.passive}"
                if clause.active_locate
                else ""
            )
            table.add_row(
                clause.action,
                clause.category,
                shortened(clause.active or "—"),
                shortened(" and ".join(p for p in (clause.passive, clause.passive_2) if p) or "—"),
                clause.relation or "—",
                clause.relation_role or "—",
                located,
            )
        self.mount(tree)
        self.mount(table)
        if result.ignored:
            self.mount(Static("ignored: " + "; ".join(result.ignored), classes="ignored"))
        if not result.clauses:
            self.mount(Static("nothing to manipulate in this instruction", classes="outcome"))
            self.busy = False

    def planning(self) -> None:
        status = self.query_one(".status", Static)
        status.update(f"{status.render()}  ·  grounding, planning, then physics…  (Esc stops)")

    def progress(self, stage: str, output: object) -> None:
        """A stage of the run finished: say so now, not when everything is done — the
        objects once grounded, each attempt's plan and then its outcome as its own row."""
        from nlmanip.recovery import Attempt
        from nlmanip.stages.ground import GroundResult
        from nlmanip.stages.motion import MotionPlan

        if stage == "ground" and isinstance(output, GroundResult) and not self._grounded:
            self.show_grounding(output)
        elif stage == "motion" and isinstance(output, MotionPlan):
            moving = sum(s.trajectory.duration_s for s in output.steps)
            self._say_status(
                f"planned {len(output.steps)} phases ({moving:.1f} s of motion) in "
                f"{output.planning_s:.2f} s; physics runs…"
            )
        elif stage == "physics" and isinstance(output, PhysicsProgress):
            self.show_physics(output)
        elif stage == "attempt" and isinstance(output, Attempt):
            self.query(".physics").remove()  # the attempt's row says how its physics ended
            self._physics = None
            if output.error is not None:  # in words, as the card's error line says it
                how = said_error(type(output.error).__name__, output.error.message)
            else:
                how = "done" if output.succeeded else plain_failure(output.failure or "no result")
            self.mount(Static(f"attempt {output.number}: {how}", classes="attempt", markup=False))

    def show_physics(self, progress: PhysicsProgress) -> None:
        """The running attempt's physics: its phase and a bar of simulated time."""
        if self._physics is None:
            said = Static(classes="physics-phase", markup=False)
            bar = ProgressBar(show_eta=False, show_percentage=False)
            self._physics = (said, bar)
            self.mount(Horizontal(said, bar, classes="physics"))
        said, bar = self._physics
        phase = (
            f"phase {progress.phase_number}/{progress.phases} {progress.phase}"
            if progress.phase_number
            else progress.phase
        )
        said.update(f"physics  {phase}  {progress.simulated_s:.1f} of ~{progress.expected_s:.1f} s")
        bar.update(total=1.0, progress=progress.fraction)

    def _say_status(self, text: str) -> None:
        status = self.query_one(".status", Static)
        first = str(status.render()).split("  ·  ")[0]
        status.update(f"{first}  ·  {text}  (Esc stops)")

    def show_run(self, result: InstructionResult) -> None:
        """Grounding, the executed phases, each stage's time, and the outcome in plain words."""
        self.busy = False
        status = self.query_one(".status", Static)
        status.update(str(status.render()).split("  ·  ")[0])
        if result.ground is not None and not self._grounded:
            self.show_grounding(result.ground)
        if result.plan is not None:
            steps: DataTable[str] = DataTable(classes="steps", show_cursor=False)
            steps.add_columns("phase", "object", "hand", "time [s]")
            for step in result.plan.steps:
                steps.add_row(
                    step.phase,
                    step.object_id or "—",
                    step.hand,
                    f"{step.trajectory.duration_s:.2f}",
                )
            self.mount(steps)
        stages = ("parse", "ground", "grasp", "motion", "simulate", "total")
        timeline = "  ".join(
            f"{s} {result.timings_s[s]:.2f} s" for s in stages if s in result.timings_s
        )
        self.mount(Static(timeline, classes="timeline"))
        if result.error is not None:
            self.mount(_error_line(type(result.error).__name__, result.error.message))
        elif result.simulation is not None:
            sim = result.simulation
            if sim.success:
                held = f", {sim.held} in the hand" if sim.held else ""
                self.mount(Static(f"done in simulation{held}", classes="success"))
            else:
                said = plain_failure(sim.failure or "")
                ended = [where_it_ended(sim, oid) for oid in _handled(result.ground)]
                where = "".join(f"; {e}" for e in ended if e)
                self.mount(Static(f"executed, but {said}{where}", classes="error", markup=False))

    def show_grounding(self, ground: GroundResult, elapsed_s: float | None = None) -> None:
        self._grounded = True
        said = ", ".join(
            f"{g.active} → {g.references}" if g and g.passive else (g.active or "—") if g else "—"
            for g in ground.grounding
        )
        took = f"  ({elapsed_s * 1000:.0f} ms)" if elapsed_s is not None else ""
        self.mount(Static(f"objects  {said}{took}", classes="grounding", markup=False))

    def ask(self, question: Question) -> None:
        """The grounding tie as a question; the person's next chat line answers it."""
        self.busy = False
        status = self.query_one(".status", Static)
        status.update(str(status.render()).split("  ·  ")[0])
        hint = (
            "answer yes, or type the instruction again"
            if question.rewrite
            else "answer in the chat: a colour, a side or an id"
        )
        asked = shortened(question.asked)
        self.mount(Static(f"{asked}  ({hint})", classes="question", markup=False))

    def show_error(self, error_type: str, message: str) -> None:
        self.busy = False
        self.query_one(".status", Static).update("")
        self.mount(_error_line(error_type, message))


def _handled(ground: GroundResult | None) -> list[str]:
    """The objects the instruction moves, once each, in the order said."""
    if ground is None:
        return []
    return list(dict.fromkeys(g.active for g in ground.grounding if g and g.active))


def _error_line(error_type: str, message: str) -> Static:
    return Static(said_error(error_type, message), classes="error", markup=False)


def said_error(error_type: str, message: str) -> str:
    """An error as the card says it: in words, a pasted blob cut."""
    return f"{plain(error_type)}: {shortened(message)}"


#: Words longer than this are shown cut, with their length: a pasted blob must not fill
#: the card once per line it is quoted in.
LONGEST_WORD = 40


def shortened(text: str) -> str:
    """`text` with each word over `LONGEST_WORD` characters cut: "aaaa…(2000 characters)"."""
    return re.sub(
        rf"\S{{{LONGEST_WORD + 1},}}", lambda m: f"{m[0][:24]}…({len(m[0])} characters)", text
    )


_AREAS = {"A": "action area (A)", "E": "environment area (E: must stay free)", "F": "free area"}


def plain_failure(failure: str) -> str:
    """A judge's failure for a person: "forbidden contact: middle touched E of mug_1" → "the
    middle finger touched mug_1's environment area (E: must stay free)"; others as they are."""
    found = re.match(r"forbidden contact: (\w+) touched ([AEF]) of (\S+)", failure)
    if found is None:
        return failure
    finger, label, obj = found.groups()
    part = "palm" if finger == "palm" else f"{finger} finger"
    return f"the {part} touched {obj}'s {_AREAS[label]}"


def plain(error_type: str) -> str:
    """An error's type as words for a person: `NoActionFound` → "no action found"."""
    words = re.sub(r"(?<=[a-z])(?=[A-Z])", " ", error_type).lower()
    return words.removesuffix(" error") if words != "internal error" else words
