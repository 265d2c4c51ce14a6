"""`nlmanip cluster` and `nlmanip labels propose|review|set|accept`: the once-per-object review."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any


def register(sub: Any) -> None:
    c = sub.add_parser("cluster", help="run the clusterer on an object (writes nothing)")
    c.add_argument("object")
    c.add_argument("--json", action="store_true")
    c.set_defaults(run=run_cluster)

    labels = sub.add_parser("labels", help="review an object's A/E/F labels once")
    verbs = labels.add_subparsers(dest="verb", metavar="VERB", required=True)
    p = verbs.add_parser("propose", help="cluster the object and store the proposal")
    p.add_argument("object")
    p.add_argument("--force", action="store_true", help="even if already validated")
    r = verbs.add_parser("review", help="list the segments and their labels")
    r.add_argument("object")
    r.add_argument("--json", action="store_true")
    r.add_argument("--png", type=Path, help="also render the segments to this PNG")
    s = verbs.add_parser("set", help="relabel one segment")
    s.add_argument("object")
    s.add_argument("segment", type=int)
    s.add_argument("label", choices=["A", "E", "F", "a", "e", "f"])
    sp = verbs.add_parser("split", help="split a segment by a plane (axis > value moves out)")
    sp.add_argument("object")
    sp.add_argument("segment", type=int)
    sp.add_argument("--axis", choices=["x", "y", "z"], required=True)
    sp.add_argument("--above", type=float, required=True, help="plane position [m], object frame")
    a = verbs.add_parser("accept", help="write the reviewed labels and mark the object validated")
    a.add_argument("object")
    a.add_argument("--by", required=True, help="who reviewed the labels")
    for verb in (p, r, s, sp, a):
        verb.set_defaults(run=run_labels)


def run_cluster(args: argparse.Namespace) -> int:
    from nlmanip.objectdb.validation import timed_segment
    from nlmanip.pipeline import Pipeline

    pipe = Pipeline()
    seg, wall = timed_segment(pipe, args.object)
    name = pipe.catalog.get(args.object).name
    segments = [s.to_json() for s in seg.segments]
    report = {
        "object": name,
        "clusterer": seg.clusterer,
        "points": len(seg.segment_of_point),
        "segments": segments,
        "time_s": round(wall, 4),
        "details": seg.details,
    }
    if args.json:
        print(json.dumps(report))
    else:
        _print_segments(name, segments, f"{wall * 1000:.0f} ms")
    return 0


def run_labels(args: argparse.Namespace) -> int:
    from nlmanip.objectdb import validation
    from nlmanip.pipeline import Pipeline

    pipe = Pipeline()
    if args.verb == "propose":
        result = validation.propose(pipe, args.object, force=args.force)
    elif args.verb == "review":
        result = validation.review(pipe, args.object)
    elif args.verb == "set":
        result = validation.relabel(pipe, args.object, args.segment, args.label)
    elif args.verb == "split":
        result = validation.split(pipe, args.object, args.segment, args.axis, args.above)
    else:
        result = validation.accept(pipe, args.object, args.by)
    if getattr(args, "png", None):
        _render(pipe, args.object, result, args.png)
    if getattr(args, "json", False):
        print(json.dumps(result.to_json()))
        return 0
    state = "validated" if result.validated else "not validated"
    _print_segments(result.name, [s.to_json() for s in result.segments], state)
    return 0


def _print_segments(name: str, segments: list[dict[str, Any]], note: str) -> None:
    print(f"{name}: {len(segments)} segments ({note})")
    for s in segments:
        edited = "" if s["label"] == s["proposed"] else f"  (proposed {s['proposed']})"
        x, y, z = s["centroid"]
        where = f"({x:+.3f}, {y:+.3f}, {z:+.3f})"
        print(f"  {s['id']:>3}  {s['label']}  {s['points']:>5} points  at {where}{edited}")


def _render(pipe: Any, name: str, result: Any, png: Path) -> None:
    from nlmanip.objectdb.ply import read_ply
    from nlmanip.objectdb.render import render_cloud, write_png

    cloud = read_ply(pipe.catalog.get(name).require_cloud())
    write_png(
        png, render_cloud(cloud.points_object, result.labels_per_point(), result.segment_of_point)
    )
    print(f"rendered {png}", file=sys.stderr)
