"""From an instruction to its execution: ground → tasks → motion plan → physics → end states.

`execute_instruction` is what `nlmanip plan` and the TUI call (through `Pipeline.execute`).
Each clause with objects becomes a `TaskGoal`; the motion planner plans them all in order; the
simulator runs the plan in a fresh world and the contract's end states decide success
(`nlmanip.judge`). After a slip the run observes and plans again (`nlmanip.recovery`).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from nlmanip.config import DEFAULT_ATTEMPTS
from nlmanip.errors import GroundingError, NlmanipError, ParseError
from nlmanip.recovery import Attempt, execute_with_recovery
from nlmanip.scene import Scene
from nlmanip.stages.ground import GroundingSession, GroundResult
from nlmanip.stages.motion import MotionPlan, MotionStep, TaskGoal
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
#: Told each stage's output as it finishes — ("ground", GroundResult), ("motion", MotionPlan),
#: ("simulate", the judged SimulationOutcome), then ("attempt", `recovery.Attempt`), the last
#: three once per attempt — while physics runs, ("physics", `PhysicsProgress`) about every
#: 0.1 s of simulated time, and after a failed attempt ("observe", the `Scene` it left), so views
#: and cards follow a run; it must not raise.
StageObserver = Callable[[str, object], None]


@dataclass(frozen=True)
class InstructionResult:
    """Everything `nlmanip plan --json` prints (`CONTRACT.md`). `plan` holds every phase
    executed, attempt after attempt; `simulation` the run as judged (the first attempt's
    initial poses, the last one's final poses); `attempts` each try; `warnings` what the
    person should know that did not stop the run."""

    text: str
    scene: str
    ground: GroundResult | None = None
    plan: MotionPlan | None = None
    simulation: SimulationOutcome | None = None
    timings_s: dict[str, float] = field(default_factory=dict)
    error: NlmanipError | None = None
    parse: ParseResult | None = None
    attempts: tuple[Attempt, ...] = ()
    warnings: tuple[str, ...] = ()

    @property
    def exit_status(self) -> int:
        """The last attempt's: 3 when its planning found nothing, 4 when its physics failed."""
        if self.error is not None:
            return self.error.exit_status
        if self.simulation is not None and not self.simulation.success:
            return 4
        return 0

    def grasp_checks(self) -> dict[str, int]:
        """How many grasps the planners tried in physics over every attempt, how many of them
        held, and how many verdicts came from the cache (`timings_s.grasp_check`: the cost)."""
        plans = [a.plan for a in self.attempts if a.plan is not None]
        total = {"tried": 0, "held": 0, "cached": 0}
        for plan in plans:
            total["tried"] += int(plan.details.get("grasp_checks", 0))
            total["held"] += int(plan.details.get("grasp_checks_held", 0))
            total["cached"] += int(plan.details.get("grasp_checks_cached", 0))
        return total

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
            "attempts": [a.to_json() for a in self.attempts],
            "warnings": list(self.warnings),
            "grasp_checks": self.grasp_checks(),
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
                passive_2=grounded.passive_2,
                distance_m=clause.distance_m,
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
    attempts: int = DEFAULT_ATTEMPTS,
) -> InstructionResult:
    """Plan and execute `text` in `scene`, the robot starting at `start`, trying up to
    `attempts` times (see `Pipeline.execute`); typed errors end up in the result, not raised.
    `on_stage` is told each stage's output as it finishes (`StageObserver`)."""
    tell = on_stage or _nobody
    timings: dict[str, float] = {}
    began = time.perf_counter()
    name = scene if isinstance(scene, str) else scene.name
    ground: GroundResult | None = None
    parsed: ParseResult | None = None
    try:
        world_scene = pipe.scene(scene) if isinstance(scene, str) else scene
        pipe.warm_up(world_scene)
        t = time.perf_counter()
        parsed = pipe.parse(text)
        timings["parse"] = time.perf_counter() - t
        t = time.perf_counter()
        ground = pipe.ground(
            text, world_scene, seed=seed, viewer=viewer, session=session, parsed=parsed
        )
        timings["ground"] = time.perf_counter() - t
        tell("ground", ground)
        tasks = tasks_of(ground)
    except ParseError as exc:
        timings["total"] = time.perf_counter() - began
        return InstructionResult(text, name, None, None, None, timings, exc)
    except NlmanipError as exc:
        timings["total"] = time.perf_counter() - began
        return InstructionResult(text, name, ground, None, None, timings, exc, parsed)
    warnings = _label_warnings(world_scene, tasks)
    run = execute_with_recovery(
        pipe, world_scene, ground, tasks, seed, attempts, start, viewer, tell
    )
    timings.update(run.timings_s)
    timings["total"] = time.perf_counter() - began
    return InstructionResult(
        text,
        name,
        ground,
        run.plan,
        run.simulation,
        timings,
        run.error,
        parsed,
        run.attempts,
        warnings,
    )


def _label_warnings(scene: Scene, tasks: tuple[TaskGoal, ...]) -> tuple[str, ...]:
    """One warning per grasped object whose labels no person has validated."""
    grasped = dict.fromkeys(t.active for t in tasks)
    said = (scene.get(oid).entry.label_warning() for oid in grasped if oid in scene.ids())
    return tuple(w for w in said if w)


def _nobody(stage: str, output: object) -> None:
    """The observer when nobody watches."""
