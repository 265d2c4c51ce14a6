"""`nlmanip grasp --object NAME --task pick|use --json [--seed N]` (and `--hand`, `--planner`,
`--friction`).

One object of the database, alone in free space: the task's graspable areas, then a
force-closure grasp on them (`CONTRACT.md`). Exit 2 for an unknown object, task, hand or
planner (the known ones listed), 3 when no grasp is found (why).
"""

from __future__ import annotations

import argparse
import json
from typing import Any

from nlmanip.errors import NlmanipError


def register(sub: Any) -> None:
    p = sub.add_parser("grasp", help="plan a task-constrained grasp on one object")
    p.add_argument("--object", required=True, help="object name or synonym (nlmanip objects)")
    p.add_argument("--task", required=True, help="pick (touch only F) or use (E stays free)")
    p.add_argument("--seed", type=int, default=0, help="for reproducible sampling")
    p.add_argument("--hand", default=None, help="hand component (default from settings)")
    p.add_argument("--planner", default=None, help="grasp component, e.g. icr, label_blind")
    p.add_argument("--friction", type=float, default=0.5, help="Coulomb coefficient (default 0.5)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from nlmanip.pipeline import Pipeline

    pipe = Pipeline()
    if args.planner:
        pipe.settings = pipe.settings.with_components(grasp=args.planner)
    try:
        grasp = pipe.plan_grasp(
            args.object, args.task, seed=args.seed, hand=args.hand, friction=args.friction
        )
    except NlmanipError as exc:
        if not args.json:
            raise
        print(json.dumps({"object": args.object, "task": args.task, "error": exc.to_json()}))
        return exc.exit_status
    warning = pipe.catalog.get(args.object).label_warning()
    if args.json:
        print(json.dumps({**grasp.to_json(), "warnings": [warning] if warning else []}))
        return 0
    if warning:
        print(f"warning: {warning}")
    print(
        f"{grasp.task} grasp of {grasp.object} with {grasp.hand}: ε = {grasp.epsilon:.4f} "
        f"(μ = {grasp.friction}), {grasp.time_s:.2f} s"
    )
    sizes = dict(grasp.regions)
    for c in grasp.contacts:
        x, y, z = c.position_object
        print(
            f"  {c.finger:8s} on {c.label}  ({x:+.3f}, {y:+.3f}, {z:+.3f}) m  "
            f"region {sizes.get(c.finger, 0)} points"
        )
    return 0
