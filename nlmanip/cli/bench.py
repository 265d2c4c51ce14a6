"""`nlmanip bench [--json] [--layouts N] [--seed S] [--stages LIST] [--physics]
[--executor local|ray [--address HOST:PORT] [--workers N]]`: stage medians and integrated vs
decoupled planning in one run.

Language parses the eval corpora, grounding the paper's six instructions on the tabletop,
grasp a pick and a use grasp of the spray and the drill, planning the paper's instructions on
N seeded random tabletop layouts with each planner (workers warm, physics only with
`--physics`). Progress goes to standard error; the report (`--json`: one object) to standard
output. Exit 0 when the benchmark ran — failed plans are measurements, not errors; 2 for a bad
option or a missing optional dependency (Ray).
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from nlmanip.benchmark.options import (
    BENCH_STAGES,
    EXECUTORS,
    MAX_LAYOUTS,
    BenchOptionError,
    BenchOptions,
    parse_stages,
)
from nlmanip.config import DEFAULT_ATTEMPTS


def register(sub: Any) -> None:
    p = sub.add_parser("bench", help="benchmark the stages; integrated vs decoupled planning")
    p.add_argument(
        "--layouts",
        type=_layouts,
        default=50,
        metavar="N",
        help=f"random tabletop layouts to plan on, 1 to {MAX_LAYOUTS} (default 50)",
    )
    p.add_argument("--seed", type=_seed, default=0, metavar="S", help="layout seed (default 0)")
    p.add_argument(
        "--stages",
        type=_stages,
        default=BENCH_STAGES,
        metavar="LIST",
        help=f"comma-separated subset of {','.join(BENCH_STAGES)} (default all)",
    )
    p.add_argument("--physics", action="store_true", help="also execute each plan in pybullet")
    p.add_argument(
        "--attempts",
        type=_attempts,
        default=DEFAULT_ATTEMPTS,
        metavar="N",
        help=f"with --physics: tries per run, replanning after a slip (default {DEFAULT_ATTEMPTS})",
    )
    p.add_argument(
        "--executor",
        choices=EXECUTORS,
        default="local",
        help="where the language batch and the planning runs run (ray: the extra nlmanip[ray])",
    )
    p.add_argument(
        "--address",
        default=None,
        metavar="HOST:PORT",
        help="with --executor ray: the Ray cluster to join (else RAY_ADDRESS, else a local Ray)",
    )
    p.add_argument(
        "--workers",
        type=_workers,
        default=None,
        metavar="N",
        help="with --executor ray: planning workers (default one per CPU of the cluster)",
    )
    p.add_argument(
        "--device-sweep",
        action="store_true",
        help="instead: each device of the scene turned every 30 degrees where it stands, and used",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def _layouts(text: str) -> int:
    value = _int(text, "the number of layouts")
    if not 1 <= value <= MAX_LAYOUTS:
        raise argparse.ArgumentTypeError(f"give 1 to {MAX_LAYOUTS} layouts, not {value}")
    return value


def _sweep(args: argparse.Namespace) -> int:
    from nlmanip.benchmark import sweep
    from nlmanip.pipeline import Pipeline

    pipe = Pipeline()
    try:
        data = sweep.report(sweep.device_sweep(pipe, seed=args.seed, attempts=args.attempts))
    finally:
        pipe.close()
    print(json.dumps(data) if args.json else sweep.to_text(data))
    return 0


def _workers(text: str) -> int:
    value = _int(text, "the number of workers")
    if value < 1:
        raise argparse.ArgumentTypeError(f"give at least 1 worker, not {value}")
    return value


def _attempts(text: str) -> int:
    value = _int(text, "the number of attempts")
    if value < 1:
        raise argparse.ArgumentTypeError(f"give at least 1 attempt, not {value}")
    return value


def _seed(text: str) -> int:
    value = _int(text, "the seed")
    if value < 0:
        raise argparse.ArgumentTypeError(f"the seed is zero or positive, not {value}")
    return value


def _int(text: str, what: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{what} is a whole number, not {text!r}") from None


def _stages(text: str) -> tuple[str, ...]:
    try:
        return parse_stages(text)
    except BenchOptionError as exc:
        raise argparse.ArgumentTypeError(exc.message) from None


def run(args: argparse.Namespace) -> int:
    from nlmanip.benchmark.report import to_json, to_text
    from nlmanip.benchmark.runner import run_bench

    if args.device_sweep:
        return _sweep(args)
    options = BenchOptions(
        layouts=args.layouts,
        seed=args.seed,
        stages=args.stages,
        physics=args.physics,
        executor=args.executor,
        attempts=args.attempts,
        address=args.address,
        workers=args.workers,
    )
    report = run_bench(options, progress=lambda line: print(line, file=sys.stderr, flush=True))
    if args.json:
        print(json.dumps(to_json(report)))
    else:
        print(to_text(report))
    return 0
