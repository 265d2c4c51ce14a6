"""A `BenchReport` as one JSON object (`nlmanip bench --json`) or as readable tables.

Planning times are summarised twice: over every attempt that reached the planner (what a
user waits for, failures included — a planner that gives up slowly is slow) and over the
plans found. Ratios compare each planner with the first one named (decoupled / integrated).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Sequence
from typing import Any

from nlmanip.benchmark.planning import PlanningRun
from nlmanip.benchmark.runner import BenchReport
from nlmanip.benchmark.stages import TimedCall
from nlmanip.benchmark.stats import TimeSummary, ratio


def to_json(report: BenchReport) -> dict[str, Any]:
    o = report.options
    out: dict[str, Any] = {
        "options": {
            "layouts": o.layouts,
            "seed": o.seed,
            "stages": list(o.stages),
            "physics": o.physics,
            "executor": o.executor,
            "workers": report.workers,
            "lost_runs": report.lost_runs,
            "scene": o.scene,
            "planners": list(o.planners),
            "margin_m": o.margin_m,
            "rounds": o.rounds,
        },
        "medians": {},
        "counts": {},
        "ratios": {},
        "stage_wall_s": {k: _r(v) for k, v in report.stage_wall_s.items()},
    }
    if "language" in o.stages:
        out["language"] = _calls(report.language, "ms")
        out["medians"]["language_ms"] = out["language"]["median_ms"]
        out["counts"]["language_instructions"] = out["language"]["runs"]
    if "grounding" in o.stages:
        out["grounding"] = _calls(report.grounding, "ms")
        out["medians"]["grounding_ms"] = out["grounding"]["median_ms"]
        out["counts"]["grounding_runs"] = out["grounding"]["runs"]
    if "grasp" in o.stages:
        out["grasp"] = _calls(report.grasp, "s")
        out["medians"]["grasp_s"] = out["grasp"]["median_s"]
        out["counts"]["grasp_runs"] = out["grasp"]["runs"]
    if "planning" in o.stages:
        planning = _planning(report.planning, o.planners, o.layouts, o.physics)
        out["planning"] = planning
        for name, summary in planning["planners"].items():
            out["medians"][f"planning_{name}_s"] = summary["planning"]["median_s"]
            out["medians"][f"pipeline_{name}_s"] = summary["pipeline_median_s"]
            out["medians"][f"planning_{name}_without_checks_s"] = summary[
                "planning_without_checks"
            ]["median_s"]
            out["counts"][f"planning_{name}_runs"] = summary["runs"]
            out["counts"][f"planning_{name}_planned"] = summary["planned"]
            if o.physics:
                physics = summary["physics"]
                out["medians"][f"physics_{name}_s"] = physics["median_s"]
                out["medians"][f"physics_{name}_real_time_factor"] = physics["real_time_factor"]
                out["counts"][f"physics_{name}_succeeded"] = physics["succeeded"]
                out["counts"][f"physics_{name}_first_attempt_succeeded"] = physics[
                    "first_attempt_succeeded"
                ]
        out["counts"]["planning_layouts"] = o.layouts
        out["ratios"].update(planning["ratios"])
    return out


def _calls(calls: Sequence[TimedCall], unit: str) -> dict[str, Any]:
    scale = 1000.0 if unit == "ms" else 1.0
    times = TimeSummary.of(c.elapsed_s * scale for c in calls)
    by_label: dict[str, list[TimedCall]] = {}
    for c in calls:
        by_label.setdefault(c.label, []).append(c)
    failures = [
        {"label": c.label, "type": c.error_type, "message": c.error_message}
        for c in calls
        if not c.ok
    ]
    return {
        "runs": len(calls),
        "ok": sum(c.ok for c in calls),
        "errors": dict(Counter(c.error_type for c in calls if not c.ok)),
        f"median_{unit}": _r(times.median_s),
        f"p90_{unit}": _r(times.p90_s),
        # a corpus of hundreds would drown the report; the paper's labels are few
        "by_label": {
            label: _r(TimeSummary.of(c.elapsed_s * scale for c in group).median_s)
            for label, group in by_label.items()
        }
        if len(by_label) <= 24
        else {},
        "failures": failures[:20],
    }


def _planning(
    runs: Sequence[PlanningRun], planners: Sequence[str], layouts: int, physics: bool
) -> dict[str, Any]:
    summaries = {n: _planner([r for r in runs if r.planner == n], physics) for n in planners}
    instructions = sorted({r.instruction for r in runs}, key=[r.instruction for r in runs].index)
    first, others = planners[0], planners[1:]
    ratios: dict[str, float | None] = {}
    for name in others:
        # from the unrounded medians: a ratio of rounded ones drifts for fast planners
        for key, found_only in (("planning", False), ("found", True)):
            mine, theirs = (_times(runs, n, found_only).median_s for n in (name, first))
            ratios[f"{key}_median_{name}_over_{first}"] = _r(ratio(mine, theirs))
    return {
        "layouts": layouts,
        "physics": physics,
        "planners": summaries,
        "ratios": ratios,
        "by_instruction": {
            text: {
                name: _planner(
                    [r for r in runs if r.planner == name and r.instruction == text], physics
                )
                for name in planners
            }
            for text in instructions
        },
        "runs": [_run_json(r) for r in runs],
        "failures": [
            {
                "layout": r.layout,
                "instruction": r.instruction,
                "planner": r.planner,
                "stage": r.stage,
                "exit_status": r.exit_status,
                "type": r.error_type or ("PhysicsFailed" if r.physics_success is False else None),
                "message": r.error_message or r.physics_failure,
            }
            for r in runs
            if not r.planned or r.physics_success is False
        ],
    }


def _run_json(r: PlanningRun) -> dict[str, Any]:
    return {
        "layout": r.layout,
        "instruction": r.instruction,
        "planner": r.planner,
        "planned": r.planned,
        "stage": r.stage,
        "exit_status": r.exit_status,
        "planning_s": _r(r.planning_s),
        "ground_s": _r(r.ground_s),
        "steps": r.steps,
        "error": r.error_type,
        "physics_success": r.physics_success,
        "physics_first_attempt_success": r.physics_first_success,
        "attempts": r.attempts,
        "physics_s": _r(r.physics_s),
        "simulated_s": _r(r.simulated_s),
        "plan_digest": r.plan_digest,
        "grasps_planned": r.grasps_planned,
        "grasps_reused": r.grasps_reused,
        "grasp_checks": r.grasp_checks,
        "grasp_check_s": _r(r.grasp_check_s),
    }


def _times(runs: Sequence[PlanningRun], planner: str, found_only: bool) -> TimeSummary:
    return TimeSummary.of(
        r.planning_s
        for r in runs
        if r.planner == planner and r.planning_s is not None and (r.planned or not found_only)
    )


def _planner(runs: Sequence[PlanningRun], physics: bool) -> dict[str, Any]:
    attempts = TimeSummary.of(r.planning_s for r in runs if r.planning_s is not None)
    found = TimeSummary.of(r.planning_s for r in runs if r.planned and r.planning_s is not None)
    pipeline = TimeSummary.of(r.pipeline_s for r in runs if r.planned and r.pipeline_s is not None)
    unchecked = TimeSummary.of(
        r.planning_s - r.grasp_check_s for r in runs if r.planning_s is not None
    )
    planned = sum(r.planned for r in runs)
    summary: dict[str, Any] = {
        "runs": len(runs),
        "planned": planned,
        "success_rate": _r(planned / len(runs)) if runs else None,
        "ground_failures": sum(r.stage == "ground" for r in runs),
        "errors": dict(Counter(r.error_type for r in runs if r.error_type)),
        "causes": dict(Counter(c for r in runs if (c := _cause(r))).most_common()),
        "planning": _summary(attempts),
        "found": _summary(found),
        "pipeline_median_s": _r(pipeline.median_s),
        # how warm the grasp store was: grasps planned during the timed plans, and read back
        "grasps_planned": sum(r.grasps_planned for r in runs),
        "grasps_reused": sum(r.grasps_reused for r in runs),
        # grasps tried in physics while planning, and planning without them
        "grasp_checks": {
            "tried": sum(r.grasp_checks for r in runs),
            "seconds": _r(sum(r.grasp_check_s for r in runs)),
        },
        "planning_without_checks": _summary(unchecked),
    }
    if physics:
        executed = [r for r in runs if r.physics_success is not None]
        succeeded = sum(bool(r.physics_success) for r in executed)
        wall = sum(r.physics_s or 0.0 for r in executed)
        summary["physics"] = {
            "executed": len(executed),
            "succeeded": succeeded,
            "first_attempt_succeeded": sum(bool(r.physics_first_success) for r in executed),
            "attempts": dict(sorted(Counter(r.attempts for r in executed).items())),
            "success_rate": _r(succeeded / len(runs)) if runs else None,
            "median_s": _r(TimeSummary.of(r.physics_s for r in executed if r.physics_s).median_s),
            # simulated seconds per second of physics wall time, over every run together
            "real_time_factor": _r(sum(r.simulated_s for r in executed) / wall) if wall else None,
        }
        # the measure of a planner: what it got done per second it spent planning
        spent = sum(r.planning_s or 0.0 for r in runs)
        summary["successes_per_planning_s"] = _r(succeeded / spent) if spent else None
    return summary


def _cause(run: PlanningRun) -> str | None:
    """What a failed run comes down to: the error type where nothing was planned, else the
    physics failure's kind (`simulation.failure` up to its first colon: "dropped", "trigger not
    pressed", "knocked over"…); None for a success."""
    if not run.planned:
        return run.error_type or run.stage
    if run.physics_success is False:
        return (run.physics_failure or "physics failed").split(":", 1)[0]
    return None


def _summary(times: TimeSummary) -> dict[str, Any]:
    return {"count": times.count, "median_s": _r(times.median_s), "p90_s": _r(times.p90_s)}


def _r(value: float | None) -> float | None:
    return None if value is None else round(value, 4)


# --- text -------------------------------------------------------------------------------------


def to_text(report: BenchReport) -> str:
    data = to_json(report)
    lines: list[str] = []
    o = report.options
    plural = "s" if report.workers != 1 else ""
    workers = f" ({report.workers} worker{plural})" if o.executor == "ray" else ""
    lost = f", {report.lost_runs} runs lost with a worker" if report.lost_runs else ""
    lines.append(f"nlmanip bench: seed {o.seed}, executor {o.executor}{workers}{lost}")
    for stage, unit in (("language", "ms"), ("grounding", "ms"), ("grasp", "s")):
        if stage in data:
            d = data[stage]
            errors = ", ".join(f"{k} {v}" for k, v in d["errors"].items()) or "none"
            lines.append(
                f"  {stage:<10} {d['runs']:4d} runs  median {_f(d[f'median_{unit}'])} {unit}  "
                f"p90 {_f(d[f'p90_{unit}'])} {unit}  errors: {errors}"
            )
    if "planning" in data:
        lines.extend(_planning_text(data["planning"], o.planners, o.physics))
    return "\n".join(lines)


def _planning_text(p: dict[str, Any], planners: Sequence[str], physics: bool) -> Iterable[str]:
    yield ""
    yield f"planning on {p['layouts']} random layouts (time in s, worker warm, physics excluded)"
    header = f"  {'':<42}" + "".join(f"{name:>26}" for name in planners)
    yield header
    rows: dict[str, list[str]] = {
        "planned (a plan was found)": [],
        "median / p90, all attempts": [],
        "median / p90, plans found": [],
        "parse → trajectory median": [],
        "grasps planned / read from the store": [],
        "grasps tried in physics / their s": [],
        "median / p90, without those tries": [],
    }
    for name in planners:
        s = p["planners"][name]
        rows["planned (a plan was found)"].append(
            f"{s['planned']}/{s['runs']} ({100 * (s['success_rate'] or 0):.0f}%)"
        )
        rows["median / p90, all attempts"].append(_pair(s["planning"]))
        rows["median / p90, plans found"].append(_pair(s["found"]))
        rows["parse → trajectory median"].append(_f(s["pipeline_median_s"]))
        rows["grasps planned / read from the store"].append(
            f"{s['grasps_planned']} / {s['grasps_reused']}"
        )
        checks = s["grasp_checks"]
        rows["grasps tried in physics / their s"].append(
            f"{checks['tried']} / {_f(checks['seconds'])}"
        )
        rows["median / p90, without those tries"].append(_pair(s["planning_without_checks"]))
    for label, cells in rows.items():
        yield f"  {label:<42}" + "".join(f"{cell:>26}" for cell in cells)
    if physics:
        for label, key in (
            ("executed successfully, first attempt", "first_attempt_succeeded"),
            ("executed successfully, final", "succeeded"),
        ):
            cells = [
                f"{p['planners'][n]['physics'][key]}/{p['planners'][n]['runs']}" for n in planners
            ]
            yield f"  {label:<42}" + "".join(f"{cell:>26}" for cell in cells)
        cells = [_f(p["planners"][n]["physics"]["real_time_factor"]) for n in planners]
        yield f"  {'physics real-time factor (simulated/wall)':<42}" + "".join(
            f"{cell:>26}" for cell in cells
        )
        cells = [_f(p["planners"][n]["successes_per_planning_s"]) for n in planners]
        yield f"  {'successes per planning second':<42}" + "".join(f"{c:>26}" for c in cells)
    for key, value in p["ratios"].items():
        yield f"  {key}: {_f(value)}"
    if any(p["planners"][n]["causes"] for n in planners):
        yield ""
        yield "  failures by cause"
        for name in planners:
            causes = p["planners"][name]["causes"]
            said = ", ".join(f"{why} {n}" for why, n in causes.items()) or "none"
            yield f"  {name:<12} {said}"
    yield ""
    executed = ", executed successfully" if physics else ""
    yield f"  by instruction (plans found{executed}, median s)"
    for text, per in p["by_instruction"].items():
        row = "".join(_instruction_cell(per[n], physics) for n in planners)
        yield f"  {text:<42}{row}"
    if p["failures"]:
        yield ""
        yield "  failures"
        for f in p["failures"]:
            yield (
                f"  layout {f['layout']:3d} {f['planner']:<11} {f['stage']:<8} "
                f"{f['type']}: {f['message']}"
            )


def _instruction_cell(s: dict[str, Any], physics: bool) -> str:
    counts = f"{s['planned']}/{s['runs']}"
    if physics:
        counts += f", {s['physics']['succeeded']} ok"
    return f"{counts:>12} {_f(s['found']['median_s']):>13}"


def _pair(s: dict[str, Any]) -> str:
    return f"{_f(s['median_s'])} / {_f(s['p90_s'])}"


def _f(value: float | None) -> str:
    return "-" if value is None else f"{value:.3f}"
