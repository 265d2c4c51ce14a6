"""`Pipeline`: the Python API the CLI, the TUI, pytest and scripts all drive.

    >>> from nlmanip import Pipeline
    >>> pipe = Pipeline()
    >>> result = pipe.parse("put the spray on top of the tray")
    >>> result.clauses[0].relation
    'on'

The pipeline picks one component per stage by name from the settings and calls it directly;
plugins observe each stage through the `nlmanip_stage_*` hooks.
"""

from __future__ import annotations

import itertools
import threading
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import replace
from types import ModuleType
from typing import Any, TypeVar

import numpy as np
import pluggy

from nlmanip.border import checked_grasp, checked_outcome, checked_parse, checked_plan, takes
from nlmanip.config import DEFAULT_ATTEMPTS, Settings
from nlmanip.errors import NlmanipError, StageFailed, UnknownTask
from nlmanip.grounding.resolver import Grounder
from nlmanip.instruction import InstructionResult, StageObserver, execute_instruction
from nlmanip.objectdb.catalog import ObjectCatalog
from nlmanip.objectdb.ply import read_ply
from nlmanip.plugins import fill_registry, make_plugin_manager
from nlmanip.registry import COMPONENT_KINDS, ComponentRegistry
from nlmanip.scene import Scene, Table, load_scene
from nlmanip.stages.grasp import (
    DEFAULT_FRICTION,
    TASKS,
    Grasp,
    GraspPlanner,
    GraspRequest,
    SupportPlane,
)
from nlmanip.stages.grasp_check import GraspCheckContext, GraspChecker
from nlmanip.stages.ground import GroundingSession, GroundResult
from nlmanip.stages.hand import Hand
from nlmanip.stages.labels import Clusterer, ClustererContext
from nlmanip.stages.motion import MotionPlan, MotionPlanner, MotionRequest
from nlmanip.stages.parse import ObjectVocabulary, Parser, ParserContext, ParseResult
from nlmanip.stages.simulate import (
    ProgressReport,
    RobotState,
    RobotWorld,
    SimulationOutcome,
    Simulator,
)
from nlmanip.stages.spatial import GoalPose, SpatialModel, Viewpoint
from nlmanip.stages.view import Viewer

#: The stages in the order an instruction flows through them (DESIGN.md). The TUI timeline, the
#: session files and the docs all read this tuple.
STAGES = (
    "parse",  # text → clauses (NLTK grammar, WordNet verb classes)
    "ground",  # clauses → scene object ids
    "spatial",  # relations → semantic fields → goal poses
    "labels",  # object database A/E/F labels (LCCP, validated once per object)
    "regions",  # graspable regions G1 / G2 from finger-reachable points
    "grasp",  # ICR force-closure grasp
    "motion",  # capability map, IK, OMPL RRTConnect
    "simulate",  # pybullet execution and end-state checks
    "view",  # meshcat and TUI views
)

T = TypeVar("T")
_RUN_IDS = itertools.count(1)


class Pipeline:
    """The nlmanip pipeline for one set of settings; components are built on first use.

    `extra_plugins` registers plugin objects that are not installed (tests, notebooks).
    """

    def __init__(
        self,
        settings: Settings | None = None,
        extra_plugins: Iterable[tuple[str, Any]] = (),
        load_entry_points: bool = True,
    ) -> None:
        self.settings = settings or Settings.load()
        extra_plugins = list(extra_plugins)
        self._extra_plugins = dict(extra_plugins)
        self.plugin_manager: pluggy.PluginManager = make_plugin_manager(
            extra_plugins, load_entry_points
        )
        self.registry = ComponentRegistry()
        fill_registry(self.plugin_manager, self.registry)
        self._catalog: ObjectCatalog | None = None
        self._parser: Parser | None = None
        self._clusterer: Clusterer | None = None
        self._spatial: SpatialModel | None = None
        self._hands: dict[str, Hand] = {}
        self._grasp: GraspPlanner | None = None
        self._simulator: Simulator | None = None
        self._motion: MotionPlanner | None = None
        self._checker: GraspChecker | None = None
        #: set by `cancel()`: the running physics stops at its next look
        self._stop = threading.Event()
        self._building = threading.RLock()
        #: which try of the current instruction runs (`nlmanip.recovery`), told to observers
        self.attempt = 1

    # --- components ---------------------------------------------------------------------------

    @property
    def catalog(self) -> ObjectCatalog:
        if self._catalog is None:
            self._catalog = ObjectCatalog.load(self.settings.paths.objectdb)
        return self._catalog

    def forget_catalog(self) -> None:
        """Reload the object database on next use (after labels or objects were written)."""
        self._catalog = None

    def vocabulary(self) -> ObjectVocabulary:
        try:
            return self.catalog.vocabulary()
        except NlmanipError:
            # An unreadable database must not stop the parser; kinds then come from WordNet
            # alone, and commands that need the database report the error themselves.
            return ObjectVocabulary()

    @property
    def parser(self) -> Parser:
        if self._parser is None:
            name = self.settings.component("parser")
            context = ParserContext(
                vocabulary=self.vocabulary(),
                cache_dir=self.settings.paths.cache,
                max_tokens=self.settings.max_tokens,
            )
            self._parser = self._build(
                "parse", "parser", name, lambda: self.registry.build_parser(name, context)
            )
        return self._parser

    @property
    def clusterer(self) -> Clusterer:
        if self._clusterer is None:
            name = self.settings.component("clusterer")
            context = ClustererContext(cache_dir=self.settings.paths.cache)
            self._clusterer = self._build(
                "labels", "clusterer", name, lambda: self.registry.build_clusterer(name, context)
            )
        return self._clusterer

    @property
    def spatial(self) -> SpatialModel:
        if self._spatial is None:
            name = self.settings.component("spatial")
            self._spatial = self._build(
                "spatial", "spatial", name, lambda: self.registry.build_spatial_model(name)
            )
        return self._spatial

    def hand(self, name: str | None = None) -> Hand:
        """A hand by name (default: the one the settings choose), built once."""
        name = name or self.settings.component("hand")
        if name not in self._hands:
            self._hands[name] = self._build(
                "grasp", "hand", name, lambda: self.registry.build_hand(name)
            )
        return self._hands[name]

    @property
    def simulator(self) -> Simulator:
        if self._simulator is None:
            name = self.settings.component("simulator")
            self._simulator = self._build(
                "simulate", "simulator", name, lambda: self.registry.build_simulator(name)
            )
        return self._simulator

    @property
    def motion_planner(self) -> MotionPlanner:
        # built once, whichever thread asks first: a second planner built in a race would
        # start a worker process nobody closes (the TUI plans on a worker thread)
        with self._building:
            if self._motion is None:
                name = self.settings.component("motion")
                self._motion = self._build(
                    "motion", "motion", name, lambda: self.registry.build_motion_planner(name)
                )
            return self._motion

    def viewer(self) -> Viewer:
        """A new viewer (the configured component); close it when done."""
        name = self.settings.component("viewer")
        return self._build("view", "viewer", name, lambda: self.registry.build_viewer(name))

    def world(self, scene: Scene | str, hand: str | None = None) -> RobotWorld:
        """A fresh simulated world of `scene` with the arm and `hand` (close it after use)."""
        world = self.scene(scene) if isinstance(scene, str) else scene
        return self.simulator.world(world, self.hand(hand), self.settings.paths.cache)

    def empty_world(self, hand: str | None = None) -> RobotWorld:
        """The robot alone (the table far below): for robot-only queries like the
        capability map."""
        nowhere = Scene("robot_only", Table((0.0, 0.0, -10.0), (0.1, 0.1, 0.1)), ())
        return self.world(nowhere, hand)

    @property
    def grasp_checker(self) -> GraspChecker | None:
        """The component that tries grasps in physics (None when the settings say `none`)."""
        name = self.settings.component("grasp_checker")
        if name in ("", "none"):
            return None
        if self._checker is None:
            context = GraspCheckContext(cache_dir=self.settings.paths.cache)
            self._checker = self._build(
                "grasp",
                "grasp_checker",
                name,
                lambda: self.registry.build_grasp_checker(name, context),
            )
        return self._checker

    @property
    def grasp_planner(self) -> GraspPlanner:
        if self._grasp is None:
            name = self.settings.component("grasp")
            self._grasp = self._build(
                "grasp", "grasp", name, lambda: self.registry.build_grasp_planner(name)
            )
        return self._grasp

    def plan_grasp(
        self,
        object_name: str,
        task: str,
        seed: int = 0,
        hand: str | None = None,
        approach_object: np.ndarray | None = None,
        friction: float = DEFAULT_FRICTION,
        support: SupportPlane | None = None,
        edge_contacts: bool = False,
    ) -> Grasp:
        """Stages `regions` and `grasp` for one object of the database, alone in free space
        (or with the given approach directions, object frame, standing on `support`), with
        Coulomb `friction`; `edge_contacts` as `GraspRequest` has it."""
        if not 0.0 <= friction <= 2.0:
            raise NlmanipError(
                f"friction must be between 0 and 2 (rubber on wood ~0.5), not {friction}"
            )
        if task not in TASKS:
            raise UnknownTask(task, TASKS)
        entry = self.catalog.get(object_name)
        cloud = read_ply(entry.require_cloud())
        hand_name = hand or self.settings.component("hand")
        request = GraspRequest(
            object=entry.name,
            cloud=cloud,
            kind=entry.kind,
            task=task,
            hand=self.hand(hand_name),
            hand_name=hand_name,
            approach_object=approach_object,
            seed=seed,
            friction=friction,
            support=support,
            edge_contacts=edge_contacts,
        )
        planner = self.grasp_planner
        return self._run(
            "grasp",
            {"request": request},
            lambda: checked_grasp(planner.plan(request), planner),
            "grasp",
        )

    def scene(self, name_or_path: str) -> Scene:
        """A scene by name (`objectdb/scenes/<name>.yaml`) or path; `UnknownScene` lists them."""
        return load_scene(name_or_path, self.catalog)

    # --- stages -------------------------------------------------------------------------------

    def parse(self, text: str) -> ParseResult:
        """Stage `parse`: one instruction → clauses (`ParseError` subclasses on bad input)."""
        parser = self.parser
        return self._run(
            "parse", {"text": text}, lambda: checked_parse(parser.parse(text), parser), "parser"
        )

    def ground(
        self,
        text: str,
        scene: Scene | str,
        seed: int = 0,
        viewer: Viewpoint | None = None,
        session: GroundingSession | None = None,
        parsed: ParseResult | None = None,
    ) -> GroundResult:
        """Stages `parse`, `ground` and `spatial`: clauses, their scene ids, ranked goal poses.

        `session` carries the object last handled into the next instruction ("now put it …");
        `parsed` is `text` already parsed (it is then not parsed again).
        """
        world = self.scene(scene) if isinstance(scene, str) else scene
        parsed = parsed or self.parse(text)
        grounder = self._grounder(world, viewer, session)
        grounding = self._run(
            "ground", {"clauses": parsed.clauses}, lambda: grounder.ground(parsed.clauses), "parser"
        )
        rng = np.random.default_rng(seed)

        def goals() -> tuple[tuple[GoalPose, ...], ...]:
            return tuple(
                tuple(grounder.goals(c, g, rng))
                for c, g in zip(parsed.clauses, grounding, strict=True)
            )

        sampled = self._run("spatial", {"grounding": grounding}, goals, "spatial")
        return GroundResult(
            text=text,
            scene=world.name,
            parse=parsed,
            grounding=grounding,
            poses={o.id: o.pose for o in world},
            goals=sampled,
            relations=tuple(
                grounder.goal_relation(c, g) for c, g in zip(parsed.clauses, grounding, strict=True)
            ),
        )

    def resample_goals(
        self, ground: GroundResult, scene: Scene, seed: int = 0, viewer: Viewpoint | None = None
    ) -> GroundResult:
        """Stage `spatial` again: the same clauses and objects, their goals sampled where
        `scene` has things now (after physics moved them; `NotExecutable` if no room is
        left)."""
        grounder = self._grounder(scene, viewer, None)
        rng = np.random.default_rng(seed)
        clauses = ground.parse.clauses

        def goals() -> tuple[tuple[GoalPose, ...], ...]:
            return tuple(
                tuple(grounder.goals(c, g, rng))
                for c, g in zip(clauses, ground.grounding, strict=True)
            )

        sampled = self._run("spatial", {"grounding": ground.grounding}, goals, "spatial")
        return replace(ground, poses={o.id: o.pose for o in scene}, goals=sampled)

    def _grounder(
        self, scene: Scene, viewer: Viewpoint | None, session: GroundingSession | None
    ) -> Grounder:
        return Grounder(scene, self.spatial, viewer, self.parser.noun_similarity, session)

    def plan_motion(self, request: MotionRequest) -> MotionPlan:
        """Stage `motion`: grasps and arm trajectories for every task of `request`, within
        the request's limits or else the settings' (`PlanningTimeout` past them)."""
        if request.limits is None:
            request = replace(request, limits=self.settings.planning)
        request = replace(request, plugins=self._plugins_for(request.components))
        planner = self.motion_planner
        plan = self._run(
            "motion",
            {"request": request},
            lambda: checked_plan(planner.plan(request), planner),
            "motion",
        )
        self._report_planned_grasps(plan)
        return plan

    def simulate(
        self,
        world: RobotWorld,
        plan: MotionPlan,
        start: RobotState | None = None,
        progress: ProgressReport | None = None,
    ) -> SimulationOutcome:
        """Stage `simulate`: run `plan` in `world`'s physics (raw measurements, unjudged),
        from `start` (default: the plan's first joints, the hand empty), telling `progress`
        how far it is if the simulator can."""
        sim = self.simulator
        stop = self._stop.is_set
        watched = {"progress": progress} if progress and takes(sim.execute, "progress") else {}
        return self._run(
            "simulate",
            {"plan": plan},
            lambda: checked_outcome(sim.execute(world, plan, start, stop, **watched), sim),
            "simulator",
        )

    def execute(
        self,
        text: str,
        scene: Scene | str,
        seed: int = 0,
        viewer: Viewpoint | None = None,
        session: GroundingSession | None = None,
        on_stage: StageObserver | None = None,
        start: RobotState | None = None,
        attempts: int = DEFAULT_ATTEMPTS,
    ) -> InstructionResult:
        """Every stage: parse, ground, plan grasp and motion, execute in physics, judge the
        end state — and after a drop, an unpressed trigger, a missed goal or an object not
        lifted, observe the world physics left and plan again, up to `attempts` tries in all
        (`nlmanip.recovery`). Typed errors are returned in the result (its `exit_status`
        says which).
        `session` carries a conversation's state into grounding, as for `ground`; `on_stage`
        is told each stage's output as it finishes (e.g. a `LiveView`); `start` is where the
        robot begins — the arm's joints and an object already in the hand, as the last run's
        `simulation.robot_end` left them (default: the ready pose, the hand empty). A
        `Conversation` threads all of these from one instruction to the next."""
        self._stop.clear()
        self.attempt = 1
        try:
            return execute_instruction(
                self, text, scene, seed, viewer, session, on_stage, start, attempts
            )
        finally:
            self.attempt = 1  # what runs next (a parse, a grasp) is no retry

    def cancel(self) -> None:
        """Stop what runs now, from any thread: planning (the worker is stopped:
        `PlanningCancelled`) or physics (`ExecutionCancelled` within 0.05 s of simulated
        time). The next `execute` runs normally."""
        self._stop.set()
        if self._motion is not None:
            self._motion.close()

    def warm_up(self, scene: Scene | None = None) -> None:
        """Let the motion planner start its worker, caches and `scene`'s world now
        (`MotionPlanner.warm_up`): `execute` calls this first, so the worker boots while the
        language stages run. A planner that cannot be built reports itself when planning."""
        try:
            planner = self.motion_planner
        except NlmanipError:
            return
        planner.warm_up(dict(self.settings.components), scene)

    def close(self) -> None:
        """Stop the motion planner's worker, if one runs, and the grasp checker's physics."""
        if self._motion is not None:
            self._motion.close()
        if self._checker is not None:
            self._checker.close()

    # --- plumbing -----------------------------------------------------------------------------

    def _plugins_for(self, components: Mapping[str, str]) -> tuple[tuple[str, str], ...]:
        """(name, module) of each `extra_plugins` plugin one of `components` comes from: the
        motion planner's worker, another process, imports them. A plugin given as an object
        that is no module cannot be imported there: refused here, saying what works."""
        needed: dict[str, str] = {}
        for kind, name in components.items():
            if kind not in COMPONENT_KINDS or name not in self.registry.names(kind):
                continue
            plugin = self.registry.get(kind, name).plugin
            if plugin not in self._extra_plugins:
                continue
            obj = self._extra_plugins[plugin]
            module = getattr(obj, "__name__", None) if isinstance(obj, ModuleType) else None
            if module is None:
                raise NlmanipError(
                    f"{kind} {name!r} comes from plugin {plugin!r}, given to Pipeline("
                    f"extra_plugins=…) as a {type(obj).__name__}; the motion planner plans in "
                    "a worker process, which can only load a plugin it can import: pass the "
                    f"plugin's module (extra_plugins=[({plugin!r}, module)]), or install it "
                    "with an 'nlmanip' entry point"
                )
            needed[plugin] = module
        return tuple(sorted(needed.items()))

    def _build(self, stage: str, kind: str, name: str, build: Callable[[], T]) -> T:
        spec = self.registry.get(kind, name)
        try:
            return build()
        except NlmanipError:
            raise
        except Exception as exc:  # a third-party component's bug, reported with its origin
            raise StageFailed(stage, name, spec.plugin, exc) from exc

    def _run(self, stage: str, inputs: dict[str, Any], call: Callable[[], T], kind: str) -> T:
        run_id = f"run-{next(_RUN_IDS)}"
        hook = self.plugin_manager.hook
        attempt = self.attempt
        hook.nlmanip_stage_started(run_id=run_id, stage=stage, inputs=inputs, attempt=attempt)
        start = time.perf_counter()
        try:
            output = call()
        except NlmanipError as exc:
            hook.nlmanip_stage_failed(run_id=run_id, stage=stage, error=exc, attempt=attempt)
            raise
        except Exception as exc:
            name = self.settings.component(kind)
            failed = StageFailed(stage, name, self.registry.get(kind, name).plugin, exc)
            hook.nlmanip_stage_failed(run_id=run_id, stage=stage, error=failed, attempt=attempt)
            raise failed from exc
        hook.nlmanip_stage_finished(
            run_id=run_id,
            stage=stage,
            output=output,
            elapsed_s=time.perf_counter() - start,
            attempt=attempt,
        )
        return output

    def run_stage(self, stage: str, inputs: dict[str, Any], call: Callable[[], T], kind: str) -> T:
        """Run `call` as stage `stage` (of component kind `kind`), told to the observer hooks
        like the pipeline's own stages: for a stage run outside it, such as a live view."""
        return self._run(stage, inputs, call, kind)

    def _report_planned_grasps(self, plan: MotionPlan) -> None:
        """Tell observers of the stages that ran inside the motion planner: `regions` and
        `grasp`, with the grasps the plan uses and the planner's time on grasps."""
        grasps: list[Grasp] = []
        for step in plan.steps:  # each grasp once, in the order the plan uses them
            if step.grasp is not None and not any(g is step.grasp for g in grasps):
                grasps.append(step.grasp)
        elapsed = {"regions": 0.0, "grasp": float(plan.details.get("grasp_s", 0.0))}
        outputs = {"regions": tuple(g.areas for g in grasps), "grasp": tuple(grasps)}
        hook = self.plugin_manager.hook
        for stage in ("regions", "grasp"):
            run_id = f"run-{next(_RUN_IDS)}"
            inputs = {"planner": plan.planner}
            hook.nlmanip_stage_started(
                run_id=run_id, stage=stage, inputs=inputs, attempt=self.attempt
            )
            hook.nlmanip_stage_finished(
                run_id=run_id,
                stage=stage,
                output=outputs[stage],
                elapsed_s=elapsed[stage],
                attempt=self.attempt,
            )
