"""`nlmanip plugins` and `nlmanip objects`: what is installed and what the database holds."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from nlmanip.objectdb import UP_AXES


def register(sub: Any) -> None:
    p = sub.add_parser("plugins", help="list installed plugins and their components")
    p.add_argument("--json", action="store_true")
    p.set_defaults(run=run_plugins)
    o = sub.add_parser("objects", help="list the objects of the database, or add one")
    o.add_argument("--json", action="store_true")
    o.set_defaults(run=run_objects)
    o_sub = o.add_subparsers(dest="objects_verb", metavar="VERB")
    add = o_sub.add_parser("add", help="import an OBJ/STL/PLY mesh as a new object")
    add.add_argument("mesh", type=Path)
    add.add_argument("--name", required=True, help="lowercase_with_underscores")
    add.add_argument(
        "--kind", required=True, choices=["passive", "tool", "device", "container", "support"]
    )
    add.add_argument(
        "--synonyms", nargs="*", default=[], help="other names, e.g. --synonyms cup 'tea cup'"
    )
    add.add_argument("--verbs", nargs="*", default=[], help="actions it affords")
    add.add_argument(
        "--scale",
        type=_scale,
        help="factor to metres, or X,Y,Z per axis (default: 1, or 0.001 if over 3 m)",
    )
    add.add_argument("--up", default="z", choices=UP_AXES, help="the mesh's up axis (default z)")
    add.add_argument("--mass", type=float, help="kg (default: from the volume)")
    add.add_argument("--replace", action="store_true", help="overwrite an object of that name")
    add.add_argument("--keep-frame", action="store_true", help="do not re-centre the mesh")
    add.add_argument("--json", action="store_true", help="print one JSON object")
    add.set_defaults(run=run_add)
    syn = o_sub.add_parser("synonyms", help="add or remove another name of an object")
    syn.add_argument("name")
    syn.add_argument("verb", choices=("add", "remove"))
    syn.add_argument("word")
    syn.set_defaults(run=run_synonyms)


def plugins_report(pipe: Any) -> dict[str, Any]:
    from nlmanip.plugins import plugin_infos
    from nlmanip.registry import COMPONENT_KINDS

    chosen = {kind: pipe.settings.component(kind) for kind in COMPONENT_KINDS}
    return {
        "plugins": [
            {
                "name": p.name,
                "module": p.module,
                "distribution": p.distribution,
                "version": p.version,
            }
            for p in plugin_infos(pipe.plugin_manager)
        ],
        "components": [
            {
                "kind": spec.kind,
                "name": spec.name,
                "plugin": spec.plugin,
                "selected": chosen.get(spec.kind) == spec.name,
                "description": spec.description,
            }
            for spec in pipe.registry
        ],
        "selected": chosen,
    }


def run_plugins(args: argparse.Namespace) -> int:
    from nlmanip.pipeline import Pipeline

    report = plugins_report(Pipeline())
    if args.json:
        print(json.dumps(report))
        return 0
    print("plugins:")
    for p in report["plugins"]:
        dist = f"  ({p['distribution']} {p['version']})" if p["distribution"] else ""
        print(f"  {p['name']:<24} {p['module']}{dist}")
    print("components:")
    for c in report["components"]:
        mark = "*" if c["selected"] else " "
        print(f" {mark} {c['kind']:<13} {c['name']:<14} from {c['plugin']:<20} {c['description']}")
    print("(* = used by the pipeline; choose others in settings or NLMANIP_<KIND>=name)")
    return 0


def objects_report(catalog: Any) -> list[dict[str, Any]]:
    from nlmanip.objectdb.summary import summarise

    return [summarise(entry) for entry in catalog]


def _scale(text: str) -> float | tuple[float, float, float]:
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"a scale is S or X,Y,Z, not {text!r}") from None
    if len(values) == 1:
        return values[0]
    if len(values) != 3:
        raise argparse.ArgumentTypeError(f"a per-axis scale is X,Y,Z, not {text!r}")
    return (values[0], values[1], values[2])


def run_add(args: argparse.Namespace) -> int:
    from nlmanip.objectdb.importer import import_mesh
    from nlmanip.pipeline import Pipeline

    pipe = Pipeline()
    report = import_mesh(
        pipe, args.mesh, args.name, args.kind, tuple(args.synonyms), tuple(args.verbs),
        args.scale, args.mass, args.keep_frame, args.up, args.replace,
    )  # fmt: skip
    if args.json:
        print(json.dumps(report.to_json()))
        return 0
    state = "new geometry: clustered, review it with `nlmanip labels review " + args.name + "`"
    if not report.geometry_changed:
        state = "unchanged geometry: labels kept"
    print(f"{args.name}: {'; '.join(report.assumptions())}")
    print(f"  {report.points} points; {state}")
    for warning in report.warnings:
        print(f"  warning: {warning}")
    return 0


def run_synonyms(args: argparse.Namespace) -> int:
    from nlmanip.config import Settings
    from nlmanip.objectdb.catalog import edit_synonyms

    names = edit_synonyms(Settings.load().paths.objectdb, args.name, args.verb, args.word)
    print(f"{args.name}: synonyms {', '.join(names) or '(none)'}")
    return 0


def run_objects(args: argparse.Namespace) -> int:
    from nlmanip.config import Settings
    from nlmanip.objectdb.catalog import ObjectCatalog

    catalog = ObjectCatalog.load(Settings.load().paths.objectdb)
    for problem in catalog.problems:  # reported, never fatal to the others
        print(f"nlmanip: skipped an object: {problem.message}", file=sys.stderr)
    rows = objects_report(catalog)
    if args.json:
        print(json.dumps(rows))
        return 0
    for r in rows:
        state = "validated" if r["validated"] else "not validated"
        labels = " ".join(f"{k}={v}" for k, v in r["labels"].items())
        print(f"{r['name']:<14} {r['kind']:<10} {r['points']:>6} points  {labels}  {state}")
    return 0
