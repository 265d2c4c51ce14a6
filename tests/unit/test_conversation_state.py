"""How a `Conversation` moves its world on, with a scripted pipeline standing in for the
stages (the real stages run in tests/integration/test_conversation_physics.py)."""

from __future__ import annotations

from typing import Any

from nlmanip.conversation import Conversation
from nlmanip.geometry import Pose
from nlmanip.instruction import InstructionResult
from nlmanip.pipeline import Pipeline
from nlmanip.stages.grasp import Grasp
from nlmanip.stages.simulate import InHand, RobotState, SimulationOutcome

LIFTED = Pose((0.3, 0.4, 0.15))
STOOD = Pose((0.34, 0.48, 0.0))


class Scripted:
    """Answers `execute` with the next outcome and remembers where each run started."""

    def __init__(self, real: Pipeline, outcomes: list[SimulationOutcome | None]) -> None:
        self.real, self.outcomes, self.starts = real, outcomes, []

    def scene(self, name: str) -> Any:
        return self.real.scene(name)

    def execute(self, text: str, scene: Any, seed: int, **kw: Any) -> InstructionResult:
        self.starts.append((kw["start"], scene.get("spray_bottle_1").pose))
        kw["session"].last_handled = "drill_1" if "drill" in text else "spray_bottle_1"
        return InstructionResult(text, scene.name, simulation=self.outcomes.pop(0))


def outcome(held: str | None, end: RobotState | None) -> SimulationOutcome:
    poses = {"spray_bottle_1": LIFTED}
    return SimulationOutcome(
        True, None, {"spray_bottle_1": STOOD}, poses, held, False, None, robot_end=end
    )


def in_hand() -> InHand:
    grasp = Grasp("spray_bottle", "pick", "dlr_hit2", 0.5, Pose((0, 0, 0.1)), {}, (), 0.03, ())
    return InHand("spray_bottle_1", grasp, Pose((0, 0, 0.12)), {}, {}, STOOD)


def test_an_object_held_by_its_grasp_stays_in_hand_for_the_next_run(pipeline: Pipeline) -> None:
    end = RobotState((0.1,) * 7, in_hand())
    home = RobotState((0.0,) * 7)
    fake = Scripted(pipeline, [outcome("spray_bottle_1", end), outcome(None, home)])
    talk = Conversation(fake, "tabletop")  # type: ignore[arg-type]
    talk.execute("take the spray")
    assert talk.holding == "spray_bottle_1" and "stays in the hand" in (talk.note or "")
    assert talk.scene.get("spray_bottle_1").pose == LIFTED
    talk.execute("put it on the tray")
    assert fake.starts[1] == (end, LIFTED)  # the second run began with it in the hand
    assert talk.holding is None and talk.robot is None and talk.note is None


def test_an_object_held_without_a_grasp_goes_back_where_it_stood(pipeline: Pipeline) -> None:
    fake = Scripted(pipeline, [outcome("spray_bottle_1", RobotState((0.0,) * 7))])
    talk = Conversation(fake, "tabletop")  # type: ignore[arg-type]
    talk.execute("take the spray")
    assert talk.holding is None and "goes back where it stood" in (talk.note or "")
    assert (
        talk.scene.get("spray_bottle_1").pose
        == pipeline.scene("tabletop").get("spray_bottle_1").pose
    )


def test_a_run_that_never_reached_physics_changes_nothing_and_reset_forgets_it(
    pipeline: Pipeline,
) -> None:
    end = RobotState((0.1,) * 7, in_hand())
    fake = Scripted(pipeline, [outcome("spray_bottle_1", end), None])
    talk = Conversation(fake, "tabletop")  # type: ignore[arg-type]
    talk.execute("take the spray")
    talk.execute("take the drill")  # e.g. NotExecutable: nothing ran
    assert talk.holding == "spray_bottle_1" and talk.scene.get("spray_bottle_1").pose == LIFTED
    assert talk.session.last_handled == "spray_bottle_1"  # "it" is still the spray
    talk.reset()
    assert talk.holding is None and talk.session.last_handled is None
    assert talk.scene.get("spray_bottle_1").pose != LIFTED
