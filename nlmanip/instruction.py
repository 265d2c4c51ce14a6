"""From an instruction to its execution: ground → tasks → motion plan → physics → end states.

`execute_instruction` is what `nlmanip plan` and the TUI call (through `Pipeline.execute`).
Each clause with objects becomes a `TaskGoal`; the motion planner plans them all in order; the
simulator runs the plan in a fresh world and the contract's end states decide success.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from nlmanip.errors import GroundingError, NlmanipError, ParseError
from nlmanip.geometry import Pose
from nlmanip.objectdb.extents import extent_of, table_extent
from nlmanip.objectdb.ply import LABEL_E, read_ply
from nlmanip.scene import TABLE_ID, Scene
from nlmanip.stages.ground import GroundingSession, GroundResult
from nlmanip.stages.motion import MotionPlan, MotionRequest, MotionStep, TaskGoal
from nlmanip.stages.outcome import Facts, end_state
from nlmanip.stages.parse import ParseResult
from nlmanip.stages.simulate import RobotState, SimulationOutcome
from nlmanip.stages.spatial import Viewpoint

if TYPE_CHECKING:
    from nlmanip.pipeline import Pipeline

#: How each phase is reported in `steps[].kind` (CONTRACT.md).
PHASE_KIND = {
    "approach": "pick", "grasp": "pick", "lift": "pick",
    "transport": "place", "place": "place", "release": "place", "retreat": "place",
    "press": "use", "apply": "use",
}  # fmt: skip
#: A tool's E area counts as at the target this close to the reference's top [m].
TOOL_REACH_M = 0.05
#: Told each stage's output as it finishes — ("ground", GroundResult), ("motion", MotionPlan),
#: ("simulate", the judged SimulationOutcome) — so views follow a run; it must not raise.
StageObserver = Callable[[str, object], None]


@dataclass(frozen=True)
class InstructionResult:
    """Everything `nlmanip plan --json` prints (`CONTRACT.md`)."""

    text: str
    scene: str
    ground: GroundResult | None = None
    plan: MotionPlan | None = None
    simulation: SimulationOutcome | None = None
    timings_s: dict[str, float] = field(default_factory=dict)
    error: NlmanipError | None = None
    parse: ParseResult | None = None

    @property
    def exit_status(self) -> int:
        if self.error is not None:
            return self.error.exit_status
        if self.simulation is not None and not self.simulation.success:
            return 4
        return 0

    def to_json(self) -> dict[str, Any]:
        g = self.ground
        parsed = g.parse if g else self.parse
        return {
            "text": self.text,
            "scene": self.scene,
            "clauses": [c.to_json() for c in parsed.clauses] if parsed else [],
            "grounding": [x.to_json() if x else None for x in g.grounding] if g else [],
            "steps": [_step_json(s) for s in self.plan.steps] if self.plan else [],
            "simulation": self.simulation.to_json() if self.simulation else None,
            "timings_s": {k: round(v, 4) for k, v in self.timings_s.items()},
            "error": self.error.to_json() if self.error else None,
            # equal on one machine for one seed; README says what may differ across machines
            "digests": {
                "plan": self.plan.digest() if self.plan else None,
                "physics": self.simulation.digest() if self.simulation else None,
            },
        }


def _step_json(step: MotionStep) -> dict[str, Any]:
    grasp = None
    if step.grasp is not None:
        grasp = {
            "hand": step.grasp.hand,
            "contacts": [c.to_json() for c in step.grasp.contacts],
            "frame": "object",
            "epsilon": round(step.grasp.epsilon, 5),
        }
    return {
        "clause": step.clause,
        "kind": PHASE_KIND.get(step.phase, "hold"),
        "phase": step.phase,
        "object": step.object_id,
        "grasp": grasp,
        "goal": dict(step.goal) if step.goal else None,
        "trajectory": {
            "waypoints": len(step.trajectory.times_s),
            "duration_s": round(step.trajectory.duration_s, 3),
        },
    }


def tasks_of(ground: GroundResult) -> tuple[TaskGoal, ...]:
    """One task per clause; a clause that names no object cannot be executed."""
    tasks = []
    for clause, grounded, goals, relation in zip(
        ground.parse.clauses, ground.grounding, ground.goals, _relations(ground), strict=True
    ):
        if grounded is None or grounded.active is None:
            raise GroundingError(
                f"'{clause.action}' names no object to act on; say which (e.g. "
                f"'{clause.action} the mug')",
                [],
            )
        tasks.append(
            TaskGoal(
                category=clause.category,
                action=clause.action,
                active=grounded.active,
                passive=grounded.passive,
                relation=relation,
                goals=tuple(goals),
            )
        )
    return tuple(tasks)


def _relations(ground: GroundResult) -> tuple[str | None, ...]:
    return ground.relations or tuple(None for _ in ground.parse.clauses)


def execute_instruction(
    pipe: Pipeline,
    text: str,
    scene: str | Scene,
    seed: int = 0,
    viewer: Viewpoint | None = None,
    session: GroundingSession | None = None,
    on_stage: StageObserver | None = None,
    start: RobotState | None = None,
) -> InstructionResult:
    """Plan and execute `text` in `scene`, the robot starting at `start` (see
    `Pipeline.execute`); typed errors end up in the result, not raised. `on_stage` is told
    each stage's output as it finishes (`StageObserver`)."""
    tell = on_stage or _nobody
    timings: dict[str, float] = {}
    began = time.perf_counter()
    name = scene if isinstance(scene, str) else scene.name
    ground: GroundResult | None = None
    plan: MotionPlan | None = None
    parsed: ParseResult | None = None
    try:
        world_scene = pipe.scene(scene) if isinstance(scene, str) else scene
        pipe.warm_up(world_scene)
        t = time.perf_counter()
        parsed = pipe.parse(text)
        timings["parse"] = time.perf_counter() - t
        t = time.perf_counter()
        ground = pipe.ground(text, world_scene, seed=seed, viewer=viewer, session=session)
        timings["ground"] = time.perf_counter() - t
        tell("ground", ground)
        tasks = tasks_of(ground)
        world = pipe.world(world_scene)
        try:
            request = MotionRequest(
                world_scene,
                tasks,
                start.arm_q_rad if start else tuple(float(v) for v in world.arm_q()),
                dict(pipe.settings.components),
                seed,
                in_hand=start.in_hand if start else None,
            )
            t = time.perf_counter()
            plan = pipe.plan_motion(request)
            planning = time.perf_counter() - t
            grasp_s = float(plan.details.get("grasp_s", 0.0))
            timings["grasp"] = grasp_s
            timings["motion"] = max(0.0, planning - grasp_s)
            tell("motion", plan)
            t = time.perf_counter()
            raw = pipe.simulate(world, plan, start)
            timings["simulate"] = time.perf_counter() - t
            outcome = judge(pipe, world_scene, tasks, raw, start, viewer)
            tell("simulate", outcome)
        finally:
            world.close()
    except ParseError as exc:
        timings["total"] = time.perf_counter() - began
        return InstructionResult(text, name, None, None, None, timings, exc)
    except NlmanipError as exc:
        timings["total"] = time.perf_counter() - began
        return InstructionResult(text, name, ground, plan, None, timings, exc, parsed)
    timings["total"] = time.perf_counter() - began
    return InstructionResult(text, name, ground, plan, outcome, timings)


def _nobody(stage: str, output: object) -> None:
    """The observer when nobody watches."""


def judge(
    pipe: Pipeline,
    scene: Scene,
    tasks: tuple[TaskGoal, ...],
    raw: SimulationOutcome,
    start: RobotState | None = None,
    viewer: Viewpoint | None = None,
) -> SimulationOutcome:
    """The simulator's measurements, checked against the last clause's end state in the
    viewer's frame; an object the run began with in the hand is judged from where it was
    picked up (`InHand`)."""
    from dataclasses import replace

    last = tasks[-1]
    initial, final = raw.initial_poses, raw.final_poses
    if start is not None and start.in_hand is not None:
        initial = {**initial, start.in_hand.object_id: start.in_hand.picked_from}
    extents = {o.id: extent_of(o.entry.require_cloud()) for o in scene}
    if TABLE_ID in (t.passive for t in tasks):
        # "the table" grounds to the support, which the simulator does not report as an object
        t = scene.table
        table = Pose((t.center[0], t.center[1], t.top_z))
        initial, final = {**initial, TABLE_ID: table}, {**final, TABLE_ID: table}
        extents[TABLE_ID] = table_extent(t.size)
    tool_at_target = None
    if last.category == "tool_use" and last.passive is not None:
        tool_at_target = _tool_reaches(pipe, scene, last.active, final, last.passive)
    facts = Facts(
        held=raw.held,
        touching_support=bool(raw.details.get("touching_support", False)),
        trigger_pressed=raw.trigger_pressed,
        tool_at_target=tool_at_target,
        dropped_in=raw.details.get("dropped_in", {}).get(last.active),
        reference_has_room_under=bool(last.goals),
        extents=extents,
        viewer=viewer,
    )
    moved = tuple(t.active for t in tasks)
    failure = end_state(
        last.category, last.relation, last.active, last.passive, initial, final, facts, moved
    )
    if failure is None and raw.forbidden_contacts:
        c = raw.forbidden_contacts[0]
        failure = f"forbidden contact: {c['finger']} touched {c['label']} of {c['object']}"
    return replace(raw, success=failure is None, failure=failure, tool_at_target=tool_at_target)


def _points(pipe: Pipeline, scene: Scene, object_id: str) -> Any:
    return read_ply(scene.get(object_id).entry.require_cloud())


def _tool_reaches(
    pipe: Pipeline, scene: Scene, tool: str, final: dict[str, Pose] | Any, target: str
) -> bool:
    cloud = _points(pipe, scene, tool)
    e = cloud.points_object[cloud.labels == LABEL_E]
    if len(e) == 0:
        return False
    e_world = final[tool].apply(e)
    if target == TABLE_ID:
        return bool(np.min(e_world[:, 2]) - scene.table.top_z <= TOOL_REACH_M)
    ref = _points(pipe, scene, target)
    ref_world = final[target].apply(ref.points_object)
    top = ref_world[:, 2].max()
    surface = ref_world[ref_world[:, 2] >= top - 0.01]
    from scipy.spatial import cKDTree

    distance, _ = cKDTree(surface).query(e_world)
    return bool(np.min(distance) <= TOOL_REACH_M)
