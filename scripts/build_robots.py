"""Regenerate objectdb/robots/<hand>.urdf for every installed hand (deterministic).

    .venv/bin/python scripts/build_robots.py

The URDFs are derived from the hand models (`nlmanip.stages.hand_urdf`); a test checks that
the committed files match what the models generate.
"""

from __future__ import annotations

from nlmanip.atomic import write_atomic
from nlmanip.pipeline import Pipeline
from nlmanip.stages.hand_urdf import hand_urdf


def main() -> int:
    pipe = Pipeline()
    root = pipe.settings.paths.objectdb / "robots"
    root.mkdir(parents=True, exist_ok=True)
    for name in pipe.registry.names("hand"):
        path = root / f"{name}.urdf"
        write_atomic(path, hand_urdf(pipe.hand(name).spec))
        print(f"{name:<14} {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
