"""`Conversation`: a simulated world that persists from one instruction to the next.

After "take the spray" the spray is in the hand, and "now put it on the tray" goes on from
there. What that takes is kept here: the scene as the last run left it (settled poses), the
robot (`RobotState`: the arm's joints and the object in the hand, as measured) and the
grounding session (who "it" is, which mug the person meant). The TUI and
`nlmanip sessions replay` both talk through one, so a replay carries the same state.

    >>> talk = Conversation(Pipeline(), "tabletop")        # doctest: +SKIP
    >>> talk.execute("take the spray").exit_status         # doctest: +SKIP
    0
    >>> talk.holding, talk.execute("now put it on the tray").exit_status   # doctest: +SKIP
    ('spray_bottle_1', 0)
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from nlmanip.instruction import InstructionResult, StageObserver
from nlmanip.scene import Scene
from nlmanip.stages.ground import GroundingSession
from nlmanip.stages.simulate import RobotState

if TYPE_CHECKING:
    from nlmanip.pipeline import Pipeline


class Conversation:
    """One scene's world between instructions (see the module docstring)."""

    def __init__(self, pipe: Pipeline, scene: str | Scene) -> None:
        self.pipe = pipe
        self.scene_name = scene if isinstance(scene, str) else scene.name
        self._source = scene
        self.session = GroundingSession()
        self._scene: Scene | None = None
        self.robot: RobotState | None = None
        #: What the last instruction did to the world that the person should be told.
        self.note: str | None = None

    @property
    def scene(self) -> Scene:
        """The scene as the last run left it (`UnknownScene` if the name is not one)."""
        if self._scene is None:
            source = self._source
            self._scene = self.pipe.scene(source) if isinstance(source, str) else source
        return self._scene

    @property
    def holding(self) -> str | None:
        """The id of the object in the hand, if any."""
        in_hand = self.robot.in_hand if self.robot is not None else None
        return in_hand.object_id if in_hand is not None else None

    def reset(self) -> None:
        """Everything back where the scene file puts it, the hand empty, "it" forgotten."""
        self._scene, self.robot, self.note = None, None, None
        self.session.last_handled = None
        self.session.choices.clear()

    def execute(
        self, text: str, seed: int = 0, on_stage: StageObserver | None = None
    ) -> InstructionResult:
        """Run `text` from where the world stands, then move the world on to where it ends."""
        scene = self.scene
        before = self.session.last_handled
        result = self.pipe.execute(
            text, scene, seed, session=self.session, on_stage=on_stage, start=self.robot
        )
        if result.simulation is None:
            # nothing ran (a typed error before physics): nothing moved, and "it" still means
            # what it meant — after "take the drill" fails for a full hand, "put it on the
            # tray" is about what the hand holds
            self.session.last_handled = before
        self._advance(scene, result)
        return result

    def _advance(self, scene: Scene, result: InstructionResult) -> None:
        self.note = None
        sim = result.simulation
        if sim is None:
            return
        end = sim.robot_end
        in_hand = end.in_hand if end is not None else None
        for oid, pose in sim.final_poses.items():
            if oid == sim.held and in_hand is None:
                # held, but not by a grasp the next run could go on with: it would float
                # where the hand was and fall, so it goes back where it stood
                self.note = f"{oid} goes back where it stood: the hand lets go of it"
                continue
            scene = scene.with_pose(oid, pose)
        self._scene = scene
        if in_hand is not None:
            self.robot = end
            self.note = (
                f"{in_hand.object_id} stays in the hand: the next instruction goes on from "
                "there (e.g. 'put it on the table')"
            )
        else:  # the hand is empty: the arm goes home to its ready pose between instructions
            self.robot = None
