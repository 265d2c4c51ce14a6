"""`nlmanip plan --scene NAME --json [--seed N] "TEXT"`: plan and execute in physics.

Exit 0 executed and succeeded; 2 bad or ungroundable input; 3 understood but not executable
(no grasp, no IK, no path, no room); 4 executed but the physics outcome failed (`CONTRACT.md`).
`--export DIR` also writes the joint trajectory and hand poses for a real robot or another
simulator. `--view` draws the run in the meshcat viewer as its stages finish and keeps serving
after the plan until interrupted; its URL goes to standard error, so standard output stays the
contract's one JSON object.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from nlmanip.cli.ground import add_scene_arguments
from nlmanip.cli.serving import catch_interrupts, wait_for_interrupt
from nlmanip.config import DEFAULT_ATTEMPTS
from nlmanip.errors import NlmanipError

if TYPE_CHECKING:
    from nlmanip.instruction import InstructionResult
    from nlmanip.pipeline import Pipeline
    from nlmanip.stages.view import Viewer
    from nlmanip.stages.view_updates import LiveView


def register(sub: Any) -> None:
    p = sub.add_parser("plan", help="plan an instruction and execute it in simulation")
    add_scene_arguments(p)
    p.add_argument("--planner", default=None, help="motion component: integrated, decoupled")
    p.add_argument("--export", type=Path, default=None, metavar="DIR", help="write trajectories")
    p.add_argument("--view", action="store_true", help="draw the run in meshcat and keep serving")
    p.add_argument(
        "--attempts",
        type=_attempts,
        default=DEFAULT_ATTEMPTS,
        metavar="N",
        help="tries in all: after a drop, an unpressed trigger, a missed goal or an object not "
        f"lifted, observe and plan again (default {DEFAULT_ATTEMPTS}; 1: a single try)",
    )
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from nlmanip.config import Settings
    from nlmanip.plugins import prestart

    settings = Settings.load()
    if args.planner:
        settings = settings.with_components(motion=args.planner)
    # the planner's worker boots while the pipeline is imported and built and the text parsed
    prestart(settings)
    from nlmanip.pipeline import Pipeline

    pipe = Pipeline(settings)
    live = _live_view(pipe, args) if args.view else None
    try:
        result = pipe.execute(
            args.text,
            args.scene,
            seed=args.seed,
            viewer=args.viewer,
            on_stage=live,
            attempts=args.attempts,
        )
    finally:
        pipe.close()
        if live is not None:
            live.close()
    try:
        return _report(result, args)
    finally:
        if live is not None:
            _serve(live.viewer)


def _report(result: InstructionResult, args: argparse.Namespace) -> int:
    if args.export is not None and result.plan is not None:
        from nlmanip.export import export_plan

        written = export_plan(result.plan, args.export)
        # standard error: with --json, standard output stays the contract's one object
        print(f"wrote {', '.join(str(p) for p in written)}", file=sys.stderr)
    if args.json:
        print(json.dumps(result.to_json()))
        return result.exit_status
    if result.error is not None:
        print(f"nlmanip: {type(result.error).__name__}: {result.error.message}")
        return result.exit_status
    assert result.plan is not None and result.simulation is not None
    for step in result.plan.steps:
        print(f"  {step.phase:<9} {step.object_id or '':<16} {step.trajectory.duration_s:5.2f} s")
    if len(result.attempts) > 1:
        for attempt in result.attempts:
            print(f"  attempt {attempt.number}: {attempt.failure or 'succeeded'}")
    for warning in result.warnings:
        print(f"  warning: {warning}")
    sim = result.simulation
    verdict = "succeeded" if sim.success else f"failed: {sim.failure}"
    print(f"executed in simulation: {verdict}")
    return result.exit_status


def _attempts(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"attempts is a whole number, not {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"give at least 1 attempt, not {value}")
    return value


def _live_view(pipe: Pipeline, args: argparse.Namespace) -> LiveView | None:
    """The run's LiveView, its URL told on standard error before planning starts; None when
    there is nothing to show (the run then reports a bad scene in its own output)."""
    from nlmanip.stages.view_updates import LiveView

    try:
        scene = pipe.scene(args.scene)
    except NlmanipError:
        return None
    viewer = pipe.viewer()
    try:
        print(f"views at {viewer.url}", file=sys.stderr, flush=True)
    except NlmanipError as exc:
        _warn(f"no views: {exc.message}")
        return None
    return LiveView(viewer, pipe, scene, args.viewer, on_error=_warn)


def _serve(viewer: Viewer) -> None:
    sys.stdout.flush()  # the plan's output is complete before the wait, even through a pipe
    catch_interrupts()  # before saying so: an interrupt sent on reading this must be caught
    print(f"serving {viewer.url} until interrupted (Ctrl-C)", file=sys.stderr, flush=True)
    try:
        wait_for_interrupt()
    finally:
        viewer.close()


def _warn(message: str) -> None:
    print(f"nlmanip: {message}", file=sys.stderr, flush=True)
