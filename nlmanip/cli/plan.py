"""`nlmanip plan --scene NAME --json [--seed N] "TEXT"`: plan and execute in physics.

Exit 0 executed and succeeded; 2 bad or ungroundable input; 3 understood but not executable
(no grasp, no IK, no path, no room); 4 executed but the physics outcome failed (`CONTRACT.md`).
`--export DIR` also writes the joint trajectory and hand poses for a real robot or another
simulator.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from nlmanip.cli.ground import add_scene_arguments


def register(sub: Any) -> None:
    p = sub.add_parser("plan", help="plan an instruction and execute it in simulation")
    add_scene_arguments(p)
    p.add_argument("--planner", default=None, help="motion component: integrated, decoupled")
    p.add_argument("--export", type=Path, default=None, metavar="DIR", help="write trajectories")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from nlmanip.pipeline import Pipeline

    pipe = Pipeline()
    if args.planner:
        pipe.settings = pipe.settings.with_components(motion=args.planner)
    try:
        result = pipe.execute(args.text, args.scene, seed=args.seed, viewer=args.viewer)
    finally:
        pipe.close()
    if args.export is not None and result.plan is not None:
        from nlmanip.export import export_plan

        export_plan(result.plan, args.export)
    if args.json:
        print(json.dumps(result.to_json()))
        return result.exit_status
    if result.error is not None:
        print(f"nlmanip: {type(result.error).__name__}: {result.error.message}")
        return result.exit_status
    assert result.plan is not None and result.simulation is not None
    for step in result.plan.steps:
        print(f"  {step.phase:<9} {step.object_id or '':<16} {step.trajectory.duration_s:5.2f} s")
    sim = result.simulation
    verdict = "succeeded" if sim.success else f"failed: {sim.failure}"
    print(f"executed in simulation: {verdict}")
    return result.exit_status
