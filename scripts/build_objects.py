"""Regenerate the built-in objects of objectdb/ from nlmanip/objectdb/designs (deterministic).

    .venv/bin/python scripts/build_objects.py [NAME ...]

An object whose mesh is unchanged keeps its cloud and validated labels; a new or changed one
gets a fresh cloud and an LCCP proposal, unvalidated, for a person to review
(`nlmanip labels review NAME`).
"""

from __future__ import annotations

import sys

from nlmanip.config import Settings
from nlmanip.objectdb.build import build_object
from nlmanip.objectdb.designs import all_designs


def main(names: list[str]) -> int:
    designs = all_designs()
    unknown = sorted(set(names) - set(designs))
    if unknown:
        print(f"unknown designs {unknown}; known: {', '.join(designs)}", file=sys.stderr)
        return 2
    root = Settings.load().paths.objectdb
    changed = []
    for name in names or list(designs):
        report = build_object(designs[name], root / name)
        state = "new or changed geometry" if report.geometry_changed else "unchanged"
        print(f"{name:<14} {report.points:>5} points  {state}")
        if report.geometry_changed:
            changed.append(name)
    if changed:
        from nlmanip.objectdb.validation import propose
        from nlmanip.pipeline import Pipeline

        pipe = Pipeline()
        for name in changed:
            proposal = propose(pipe, name, force=True)
            print(f"{name:<14} proposed {len(proposal.segments)} segments for review")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
