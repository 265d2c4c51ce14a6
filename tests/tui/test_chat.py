"""The chat screen, driven by Textual's Pilot against the real pipeline."""

from __future__ import annotations

import pytest
from pilot import say
from textual.widgets import Collapsible, DataTable, Static

from nlmanip.pipeline import Pipeline
from nlmanip.stages.simulate import PhysicsProgress
from nlmanip.tui.app import NlmanipApp
from nlmanip.tui.widgets.history_input import HistoryInput
from nlmanip.tui.widgets.instruction_card import InstructionCard


async def test_an_instruction_becomes_a_card_with_tree_and_clauses(pipeline: Pipeline) -> None:
    app = NlmanipApp(pipeline, execute=False)
    async with app.run_test(size=(120, 40)) as pilot:
        await say(pilot, "Take the mug that is behind the plate and put it on the tray")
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
    app = NlmanipApp(pipeline, execute=False)
    async with app.run_test() as pilot:
        await say(pilot, "the red cup")
        errors = app.screen.query(".error")
        assert len(errors) == 1
        shown = str(errors.first(Static).render())
        assert shown.startswith("no action found: ")  # words, not the error's class name
        assert "say what to do" in shown and "Traceback" not in shown


async def test_history_walks_back_with_up_and_down(pipeline: Pipeline) -> None:
    app = NlmanipApp(pipeline, execute=False)
    async with app.run_test() as pilot:
        await say(pilot, "take the spray")
        await say(pilot, "use the drill")
        prompt = app.screen.query_one(HistoryInput)
        await pilot.press("up")
        assert prompt.value == "use the drill"
        await pilot.press("up")
        assert prompt.value == "take the spray"
        await pilot.press("down", "down")
        assert prompt.value == ""
        assert len(app.screen.query(InstructionCard)) == 2


@pytest.mark.slow
async def test_an_instruction_is_executed_and_the_card_says_how_it_went(
    pipeline: Pipeline, monkeypatch: pytest.MonkeyPatch
) -> None:
    shown: list[str] = []  # the card's physics row, each time it changed
    show_physics = InstructionCard.show_physics

    def seen(card: InstructionCard, progress: PhysicsProgress) -> None:
        show_physics(card, progress)
        assert card._physics is not None  # mounted now, laid out a moment later
        shown.append(str(card._physics[0].render()))

    monkeypatch.setattr(InstructionCard, "show_physics", seen)
    app = NlmanipApp(pipeline)
    async with app.run_test(size=(120, 50)) as pilot:
        await say(pilot, "take the spray")
        card = app.screen.query_one(InstructionCard)
        assert not card.busy
        # while physics ran the card showed each phase with the simulated time, then the
        # attempt's row took the bar's place
        phases_shown = [s.split()[3] for s in shown if s.startswith("physics  phase")]
        assert list(dict.fromkeys(phases_shown)) == ["approach", "grasp", "lift"], shown
        assert " of ~" in shown[-1] and not card.query(".physics")
        phases = card.query(".steps").first(DataTable)
        assert [phases.get_row_at(i)[0] for i in range(phases.row_count)] == [
            "approach",
            "grasp",
            "lift",
        ]
        assert "done in simulation, spray_bottle_1 in the hand" in str(
            card.query(".success").first(Static).render()
        )
        timeline = str(card.query(".timeline").first(Static).render())
        assert "grasp" in timeline and "simulate" in timeline
        # filled in as the stages ended: the objects once, then each attempt as its own row
        assert len(card.query(".grounding")) == 1
        assert [str(a.render()) for a in card.query(".attempt").results(Static)] == [
            "attempt 1: done"
        ]
        assert "spray_bottle_1 stays in the hand" in str(
            app.screen.query(".note").last(Static).render()
        )
        # the world persisted: the next instruction starts with the spray in the hand
        await say(pilot, "now put it on the tray")
        placed = app.screen.query(InstructionCard).last()
        assert not placed.busy
        table = placed.query(".steps").first(DataTable)
        phases = [table.get_row_at(i)[0] for i in range(table.row_count)]
        assert phases[0] == "transport" and "grasp" not in phases, phases
        assert "done in simulation" in str(placed.query(".success").first(Static).render())
        await say(pilot, "/reset")
        assert "back as it was" in str(app.screen.query(".note").last(Static).render())
        recorded = sorted(pipeline.settings.paths.sessions.glob("*/0001.json"))
        assert recorded, "the instruction was not recorded in a session"
        session_id = recorded[-1].parent.name
        await say(pilot, f"/open {session_id}")
        replayed = [str(w.render()) for w in app.screen.query(".replayed").results(Static)]
        assert replayed[-3:] == [
            "1. take the spray  →  succeeded",
            "2. now put it on the tray  →  succeeded",
            "3. /reset  →  the world put back as the scene has it",  # replays reset there too
        ], replayed


async def test_an_unknown_object_says_what_is_there(pipeline: Pipeline) -> None:
    app = NlmanipApp(pipeline)
    async with app.run_test(size=(120, 40)) as pilot:
        await say(pilot, "take the banana")
        shown = str(app.screen.query(".error").last(Static).render())
        assert "no banana" in shown and "spray_bottle_1" in shown and "Traceback" not in shown


@pytest.mark.slow
async def test_clearing_the_chat_while_an_instruction_runs_drops_its_result(
    pipeline: Pipeline,
) -> None:
    """Ctrl+L while a run is under way: the run's result arrives for a card that is gone and
    is dropped; the app lives on (it used to die of NoMatches '#card-1')."""
    app = NlmanipApp(pipeline)
    async with app.run_test(size=(120, 40)) as pilot:
        prompt = app.screen.query_one(HistoryInput)
        prompt.value = "take the bottle"
        await pilot.press("enter")
        await pilot.pause(0.5)  # parsed and grounded: the plan and physics are running
        await pilot.press("ctrl+l")
        await app.workers.wait_for_complete()
        await pilot.pause()
        assert app.is_running and app.return_code is None
        assert not app.screen.query(InstructionCard)
        await say(pilot, "/reset")
        await say(pilot, "take the spray")  # and the next instruction works as ever
        assert len(app.screen.query(InstructionCard)) == 1
        assert not app.screen.query_one(InstructionCard).busy


async def test_a_word_that_is_no_verb_is_refused_plainly_and_nothing_runs(
    pipeline: Pipeline,
) -> None:
    app = NlmanipApp(pipeline)
    async with app.run_test(size=(120, 40)) as pilot:
        await say(pilot, "asdf the spray")
        card = app.screen.query_one(InstructionCard)
        shown = str(card.query(".error").first(Static).render())
        assert (
            shown.startswith("unknown verb: 'asdf' is no verb I know") and "Traceback" not in shown
        )
        assert not card.query(".steps") and not card.query(".success")


async def test_help_the_scene_list_and_the_header_tell_a_newcomer_where_they_are(
    pipeline: Pipeline,
) -> None:
    from nlmanip.tui.screens.help import HelpScreen

    app = NlmanipApp(pipeline, execute=False)
    async with app.run_test(size=(120, 40)) as pilot:
        assert app.sub_title == "scene tabletop"
        for opener in ("f1", "/help", "?"):
            if opener == "f1":
                await pilot.press("f1")
            else:
                await say(pilot, opener)
            await pilot.pause()
            assert isinstance(app.screen, HelpScreen), opener
            shown = " ".join(str(w.render()) for w in app.screen.query(Static))
            assert "Escape" in shown and "/scene NAME" in shown and "use the drill" in shown
            await pilot.press("escape")
            await pilot.pause()
        await say(pilot, "/scene")
        listed = str(app.screen.query(".note").last(Static).render())
        assert "tabletop (this one)" in listed and "kitchen" in listed
        await say(pilot, "/scene kitchen")
        assert app.sub_title == "scene kitchen"
        commands = [c.title for c in app.get_system_commands(app.screen)]
        assert {"Help", "Objects", "Reset", "Scene pantry"} <= set(commands)


def test_a_forbidden_contact_is_said_plainly() -> None:
    from nlmanip.tui.widgets.instruction_card import plain_failure

    assert plain_failure("forbidden contact: middle touched E of mug_1") == (
        "the middle finger touched mug_1's environment area (E: must stay free)"
    )
    assert plain_failure("dropped: x fell") == "dropped: x fell"


async def test_a_pasted_blob_is_shown_cut_not_echoed_whole(pipeline: Pipeline) -> None:
    app = NlmanipApp(pipeline, execute=False)
    blob = "x" * 2000
    async with app.run_test(size=(120, 40)) as pilot:
        await say(pilot, f"take the {blob}")
        card = app.screen.query(InstructionCard).last()
        text = " ".join(str(w.render()) for w in card.query(Static).results(Static))
        assert blob not in text and "(2000 characters)" in text


async def test_an_attempt_stopped_by_an_error_says_it_in_words(pipeline: Pipeline) -> None:
    from nlmanip.errors import ExecutionCancelled
    from nlmanip.recovery import Attempt

    app = NlmanipApp(pipeline, execute=False)
    async with app.run_test(size=(120, 40)) as pilot:
        card = InstructionCard(99, "put the spray on top of the tray")
        await app.screen.query_one("#chat").mount(card)
        card.progress("attempt", Attempt(1, error=ExecutionCancelled(1.8)))
        await pilot.pause()
        row = str(card.query(".attempt").first(Static).render())
        assert row.startswith("attempt 1: execution cancelled: stopped on request"), row
        assert "ExecutionCancelled" not in row


async def test_the_same_input_gives_the_same_card_every_time(pipeline: Pipeline) -> None:
    def shape(card: InstructionCard) -> list[tuple[str, tuple[str, ...], bool]]:
        return [
            (type(w).__name__, tuple(sorted(w.classes)), w.region.height > 0) for w in card.children
        ]

    app = NlmanipApp(pipeline)
    async with app.run_test(size=(160, 50)) as pilot:
        for text in ("asdf qwer", "put the spray on the moon", "clean the table with the sponge"):
            await say(pilot, text)
            await say(pilot, text)
            first, again = list(app.screen.query(InstructionCard))[-2:]
            assert shape(first) == shape(again), text
            assert all(shown for _, _, shown in shape(first)), f"{text}: a part is not drawn"
            if text != "asdf qwer":  # a refused verb has no clauses to show
                assert first.query(".clauses"), f"{text}: the clause table is missing"
