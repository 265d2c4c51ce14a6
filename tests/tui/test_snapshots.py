"""SVG snapshots of the main screens, taken with Textual's own `export_screenshot`.

The stored SVGs in snapshots/ are compared by the text they show, placed on the terminal grid:
Textual's class names hash the whole render and colours change with themes, while what a screen
says (and where) is what a person reads. Times are masked. Regenerate after an intended change
with `NLMANIP_UPDATE_SNAPSHOTS=1 .venv/bin/pytest tests/tui/test_snapshots.py` and look at the
SVGs before committing them.
"""

from __future__ import annotations

import difflib
import html
import os
import re
from pathlib import Path

import pytest
from rich.cells import cell_len
from textual.app import App
from textual.widgets import Input

from nlmanip.pipeline import Pipeline
from nlmanip.tui.app import NlmanipApp
from nlmanip.tui.screens.review import ReviewScreen
from nlmanip.tui.widgets.area_labels import AREA_STYLES
from nlmanip.tui.widgets.history_input import HistoryInput

SNAPSHOTS = Path(__file__).parent / "snapshots"
SIZE = (100, 28)
_TEXT = re.compile(
    r'<text class="[^"]*" x="([\d.]+)" y="[\d.]+" textLength="[\d.]+" '
    r'clip-path="url\(#[^"]*-line-(\d+)\)">(.*?)</text>'
)
_CHAR_WIDTH = 12.2  # rich's export_svg: font size 20 × 0.61
_TIMES = re.compile(r"\d+(?:\.\d+)? (ms|s)\b")


def screen_text(svg: str) -> list[str]:
    """The characters of each terminal line, at their columns; times masked."""
    lines: dict[int, list[tuple[int, str]]] = {}
    for x, line, content in _TEXT.findall(svg):
        text = html.unescape(content).replace("\xa0", " ")
        lines.setdefault(int(line), []).append((round(float(x) / _CHAR_WIDTH), text))
    out = []
    for number in range(max(lines, default=-1) + 1):
        row = ""
        for column, text in sorted(lines.get(number, [])):
            row += " " * max(0, column - cell_len(row)) + text
        masked = _TIMES.sub(r"# \1", row.rstrip())
        # a masked time is shorter by a varying amount: that row keeps its words, not its gaps
        out.append(re.sub(" {2,}", "  ", masked) if masked != row.rstrip() else masked)
    return out


def check(app: App[None], name: str, tmp_path: Path) -> None:
    svg = app.export_screenshot(title=name)
    stored = SNAPSHOTS / f"{name}.svg"
    if os.environ.get("NLMANIP_UPDATE_SNAPSHOTS") == "1":
        SNAPSHOTS.mkdir(exist_ok=True)
        stored.write_text(svg, encoding="utf-8")
        return
    if not stored.is_file():
        pytest.fail(f"no snapshot {stored.name}; make it with NLMANIP_UPDATE_SNAPSHOTS=1")
    expected, actual = screen_text(stored.read_text(encoding="utf-8")), screen_text(svg)
    if expected != actual:
        (tmp_path / stored.name).write_text(svg, encoding="utf-8")
        diff = "\n".join(difflib.unified_diff(expected, actual, "stored", "now", lineterm=""))
        pytest.fail(f"{stored.name} differs (new SVG in {tmp_path}):\n{diff}")


async def _settle(pilot) -> None:  # type: ignore[no-untyped-def]
    await pilot.pause()
    await pilot.app.workers.wait_for_complete()
    await pilot.pause()


def test_screen_text_places_runs_on_the_grid() -> None:
    svg = (
        '<text class="t-r1" x="12.2" y="20" textLength="24.4" clip-path="url(#t-line-0)">ab</text>'
        '<text class="t-r2" x="61" y="20" textLength="12.2" clip-path="url(#t-line-0)">c</text>'
        '<text class="t-r1" x="0" y="44" textLength="85.4" clip-path="url(#t-line-1)">'
        "parse&#160;12.5 ms</text>"
    )
    assert screen_text(svg) == [" ab  c", "parse # ms"]
    assert screen_text(svg.replace("12.5", "7.25")) == screen_text(svg)


async def test_chat_with_a_question_and_its_answer(db_pipeline: Pipeline, tmp_path: Path) -> None:
    app = NlmanipApp(db_pipeline, scene="two_spoons", execute=False)
    async with app.run_test(size=(100, 48)) as pilot:  # tall enough that nothing scrolls
        prompt = app.screen.query_one(HistoryInput)
        for line in ("take the spoon", "the left one"):
            prompt.value = line
            await pilot.press("enter")
            await _settle(pilot)
        check(app, "chat", tmp_path)


async def test_objects_screen(db_pipeline: Pipeline, tmp_path: Path) -> None:
    app = NlmanipApp(db_pipeline, execute=False)
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("f2")
        await _settle(pilot)
        check(app, "objects", tmp_path)


async def test_review_screen(db_pipeline: Pipeline, tmp_path: Path) -> None:
    app = NlmanipApp(db_pipeline, execute=False)
    async with app.run_test(size=SIZE) as pilot:
        app.push_screen(ReviewScreen(db_pipeline, "knife"))
        await _settle(pilot)
        app.screen.query_one("#by", Input).value = "reviewer"
        await pilot.press("e")
        await pilot.pause()
        check(app, "review", tmp_path)
        # the labels wear the views' colours, A and E told apart as in the 3-D views
        svg = app.export_screenshot(title="review").lower()
        for label in ("A", "E", "F"):
            colour = AREA_STYLES[label].split(" on ")[-1]
            assert f'fill="{colour}"' in svg, f"{label} is not drawn in {colour}"
