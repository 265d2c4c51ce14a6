"""`nlmanip eval parse FILE.jsonl [--executor local|ray [--address HOST:PORT] [--workers N]]`:
per-field accuracy and record-exact rate on gold clauses. With Ray a large corpus is parsed in
one chunk per worker, each in its own warm pipeline; the scores are the same as local."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from nlmanip.errors import NlmanipError
from nlmanip.evaluation import (
    FIELDS,
    STATED_FIELDS,
    Score,
    load_gold,
    parse_texts,
    score_records,
)


def register(sub: Any) -> None:
    p = sub.add_parser("eval", help="score a component against gold data")
    what = p.add_subparsers(dest="what", metavar="WHAT", required=True)
    parse = what.add_parser("parse", help="score the parser on a gold JSONL file")
    parse.add_argument("file", type=Path)
    parse.add_argument("--json", action="store_true")
    parse.add_argument("--misses", action="store_true", help="list the records not exact")
    parse.add_argument(
        "--executor",
        choices=("local", "ray"),
        default="local",
        help="where the corpus is parsed (ray: the extra nlmanip[ray])",
    )
    parse.add_argument(
        "--address",
        default=None,
        metavar="HOST:PORT",
        help="with --executor ray: the Ray cluster to join (else RAY_ADDRESS, else a local Ray)",
    )
    parse.add_argument(
        "--workers", type=int, default=None, metavar="N", help="with --executor ray: chunks"
    )
    parse.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from nlmanip.config import Settings
    from nlmanip.errors import ConfigError

    if args.workers is not None and args.workers < 1:
        raise ConfigError(f"--workers must be at least 1, not {args.workers}")
    if args.executor == "local" and (args.workers is not None or args.address):
        raise ConfigError("--workers and --address go with --executor ray")
    records = load_gold(args.file)
    texts = [r.text for r in records]
    settings = Settings.load()
    if args.executor == "ray":
        from nlmanip.ray_cluster import RayCluster

        with RayCluster(args.address, cpus=args.workers) as cluster:
            parsed = cluster.map_chunks(parse_texts, texts, settings, chunks=args.workers)
    else:
        parsed = parse_texts(texts, settings)
    answers = iter(parsed)

    def answer(_text: str) -> list[dict[str, Any]]:
        result = next(answers)  # score_records asks in the records' order
        if isinstance(result, NlmanipError):
            raise result
        return result

    every, certain = score_records(records, answer)
    if args.json:
        print(
            json.dumps(
                {
                    "file": str(args.file),
                    "all": every.to_json(),
                    "certain": certain.to_json(),
                    "misses": every.misses if args.misses else None,
                }
            )
        )
        return 0
    print(f"{args.file}: {every.records} records ({certain.records} not marked uncertain)")
    print(f"{'field':<16}{'all':>8}{'certain':>10}")
    for name in FIELDS:
        print(f"{name:<16}{every.accuracy(name):>8.3f}{certain.accuracy(name):>10.3f}")
    for name in STATED_FIELDS:  # optional fields, where the gold states them
        if every.stated[name]:
            print(
                f"{name:<16}{every.accuracy(name):>8.3f}{certain.accuracy(name):>10.3f}"
                f"  (stated in {every.stated[name]} clauses)"
            )
    print(f"{'record exact':<16}{every.exact_rate:>8.3f}{certain.exact_rate:>10.3f}")
    if args.misses:
        _print_misses(every)
    return 0


def _print_misses(score: Score) -> None:
    for miss in score.misses:
        why = miss["error"]["message"] if miss["error"] else ", ".join(miss["wrong"])
        print(f"  {miss['id']}: {miss['text']!r} — {why}")
