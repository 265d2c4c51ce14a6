"""One instruction in the chat: its text, then the stages' outputs as they arrive."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.containers import Vertical
from textual.widgets import Collapsible, DataTable, Static

from nlmanip.stages.parse import ParseResult, indented_tree

CLAUSE_COLUMNS = ("action", "category", "active", "passive", "relation", "role", "located by")


class InstructionCard(Vertical):
    """A card that fills in: parse tree (collapsible), clause table, timings, outcome."""

    def __init__(self, card_id: int, text: str) -> None:
        super().__init__(id=f"card-{card_id}", classes="card")
        self.text = text

    def compose(self) -> ComposeResult:
        yield Static(f"[b]you[/b]  {self.text}", classes="said", markup=True)
        yield Static("parsing…", classes="status")

    def show_parse(self, result: ParseResult, elapsed_s: float) -> None:
        self.query_one(".status", Static).update(f"parse  {elapsed_s * 1000:.1f} ms")
        tree = Collapsible(Static(indented_tree(result.tree), classes="tree"), title="parse tree")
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
                clause.active or "—",
                clause.passive or "—",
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

    def show_error(self, error_type: str, message: str) -> None:
        self.query_one(".status", Static).update("")
        self.mount(Static(f"{error_type}: {message}", classes="error", markup=False))
