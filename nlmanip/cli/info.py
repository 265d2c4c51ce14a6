"""`nlmanip plugins` and `nlmanip objects`: what is installed and what the database holds."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any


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
    add.add_argument("--scale", type=float, help="factor to metres (default: 1, or 0.001 if huge)")
    add.add_argument("--mass", type=float, help="kg (default: from the volume)")
    add.add_argument("--keep-frame", action="store_true", help="do not re-centre the mesh")
    add.set_defaults(run=run_add)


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


def run_add(args: argparse.Namespace) -> int:
    from nlmanip.objectdb.importer import import_mesh
    from nlmanip.pipeline import Pipeline

    pipe = Pipeline()
    report = import_mesh(
        pipe, args.mesh, args.name, args.kind, tuple(args.synonyms), tuple(args.verbs),
        args.scale, args.mass, args.keep_frame,
    )  # fmt: skip
    state = "new geometry: clustered, review it with `nlmanip labels review " + args.name + "`"
    if not report.geometry_changed:
        state = "unchanged geometry: labels kept"
    print(f"{args.name}: {report.points} points; {state}")
    return 0


def run_objects(args: argparse.Namespace) -> int:
    from nlmanip.config import Settings
    from nlmanip.objectdb.catalog import ObjectCatalog

    rows = objects_report(ObjectCatalog.load(Settings.load().paths.objectdb))
    if args.json:
        print(json.dumps(rows))
        return 0
    for r in rows:
        state = "validated" if r["validated"] else "not validated"
        labels = " ".join(f"{k}={v}" for k, v in r["labels"].items())
        print(f"{r['name']:<14} {r['kind']:<10} {r['points']:>6} points  {labels}  {state}")
    return 0
