"""`LiveView`: a run's stages drawn in a `Viewer` as they finish.

Pass one as the `on_stage` observer of `Pipeline.execute`: after grounding it draws the scene
with the robot, the labelled clouds of the clause's objects, the sampled goals and the semantic
field; after motion the first grasp with its regions, and the plan as an animation. The views
serve the person watching, so a failure to draw is reported through `on_error`, never raised
into the run it shows.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from nlmanip.errors import NlmanipError
from nlmanip.grounding.resolver import Grounder
from nlmanip.objectdb.ply import read_ply
from nlmanip.scene import Scene
from nlmanip.stages.ground import GroundResult
from nlmanip.stages.motion import MotionPlan
from nlmanip.stages.simulate import RobotWorld
from nlmanip.stages.spatial import Viewpoint
from nlmanip.stages.view import Viewer
from nlmanip.stages.view_animation import animate
from nlmanip.stages.view_data import field_points, finger_regions

if TYPE_CHECKING:
    from nlmanip.pipeline import Pipeline


class LiveView:
    """Draws one instruction's stages in `viewer`; `scene` is the scene as the run starts and
    `viewpoint` the one it grounds with. Call `close()` after the run (it holds a world for
    the robot's kinematics)."""

    def __init__(
        self,
        viewer: Viewer,
        pipe: Pipeline,
        scene: Scene,
        viewpoint: Viewpoint | None = None,
        on_error: Callable[[str], None] | None = None,
    ) -> None:
        self.viewer, self.pipe, self.scene = viewer, pipe, scene
        self.viewpoint = viewpoint
        self.on_error = on_error
        self.errors: list[str] = []
        #: The stages drawn so far, in order, with what each drew.
        self.drawn: list[tuple[str, tuple[str, ...]]] = []
        self._world: RobotWorld | None = None
        self._clouds: list[str] = []  # the objects whose clouds are drawn

    def __call__(self, stage: str, output: object) -> None:
        try:
            if stage == "ground" and isinstance(output, GroundResult):
                self.drawn.append((stage, self.grounded(output)))
            elif stage == "motion" and isinstance(output, MotionPlan):
                # each attempt's plan drawn is the view stage of that attempt, for the hooks
                plan = output
                drawn = self.pipe.run_stage(
                    "view", {"plan": plan}, lambda: self.planned(plan), "viewer"
                )
                self.drawn.append((stage, drawn))
            elif stage == "observe" and isinstance(output, Scene):
                self.drawn.append((stage, self.observed(output)))
            elif stage == "simulate":  # nothing to draw; an "attempt" is no stage at all
                self.drawn.append((stage, ()))
        except NlmanipError as exc:
            self._report(f"the view of stage {stage} was not drawn: {exc.message}")
        except Exception as exc:  # a viewer bug or a dead server must not stop the run
            self._report(f"the view of stage {stage} was not drawn: {exc!r}")

    def grounded(self, ground: GroundResult) -> tuple[str, ...]:
        """Scene and robot, the clause's objects' clouds, goals and the first goal's field."""
        self.draw_scene()
        shown = ["scene"]
        ids = [i for g in ground.grounding if g for i in (g.active, g.passive) if i]
        for object_id in dict.fromkeys(ids):
            if self._draw_cloud(object_id):
                shown.append(f"cloud {object_id}")
                self._clouds.append(object_id)
        goals = [goal for clause in ground.goals for goal in clause]
        self.viewer.show_goals(goals)
        shown.append(f"{len(goals)} goals")
        grounder = Grounder(self.scene, self.pipe.spatial, self.viewpoint)
        for clause, grounded in zip(ground.parse.clauses, ground.grounding, strict=True):
            field = grounder.goal_field(clause, grounded)
            if field is not None:
                self.viewer.show_field(field_points(field, self.scene.table))
                shown.append(f"field {field.relation} {field.reference_id}")
                break
        return tuple(shown)

    def draw_scene(self, arm_q_rad: Sequence[float] | None = None) -> None:
        """The scene and the robot (its arm at `arm_q_rad`, default ready): a new picture,
        without what earlier runs drew (`Viewer.show_scene`)."""
        q = np.asarray(arm_q_rad, float) if arm_q_rad is not None else None
        self.viewer.show_scene(self.scene, self.world().robot_visuals(q))

    def observed(self, scene: Scene) -> tuple[str, ...]:
        """A retry starts from the world physics left: the scene again as it is now, and the
        clouds of the objects the run is about where they stand now. The robot's world stays:
        it serves only the robot's kinematics, which the objects' poses do not change."""
        self.scene = scene
        self.draw_scene()
        drawn = [f"cloud {object_id}" for object_id in self._clouds if self._draw_cloud(object_id)]
        return ("scene", *drawn)

    def _draw_cloud(self, object_id: str) -> bool:
        """The object's labelled cloud where it stands in `scene`; False if it is not there."""
        if object_id not in self.scene.ids():
            return False
        obj = self.scene.get(object_id)
        self.viewer.show_cloud(object_id, read_ply(obj.entry.require_cloud()), obj.pose)
        return True

    def planned(self, plan: MotionPlan) -> tuple[str, ...]:
        """The first grasp with its regions where its object stands, then the animation."""
        shown = []
        step = next((s for s in plan.steps if s.grasp and s.object_id), None)
        riders: dict[str, str] = {}
        if step is not None and step.grasp is not None and step.object_id in self.scene.ids():
            obj = self.scene.get(str(step.object_id))
            self.viewer.show_grasp(step.grasp, obj.pose)
            regions = finger_regions(step.grasp, read_ply(obj.entry.require_cloud()))
            self.viewer.show_regions(regions, obj.pose)
            shown += ["grasp", f"regions of {len(regions)} fingers"]
            riders = {"grasp": obj.id, "regions": obj.id}
        hand = self.pipe.hand().spec
        open_hand = {f.name: tuple(float(v) for v in f.open_q()) for f in hand.fingers}
        animation = replace(animate(self.world(), plan, open_hand), riders=riders)
        self.viewer.show_trajectory(animation)
        shown.append(f"{len(animation.frames)} frames")
        return tuple(shown)

    def world(self) -> RobotWorld:
        if self._world is None:
            self._world = self.pipe.world(self.scene)
        return self._world

    def close(self) -> None:
        if self._world is not None:
            self._world.close()
            self._world = None

    def _report(self, message: str) -> None:
        self.errors.append(message)
        if self.on_error is not None:
            self.on_error(message)
