"""A seed fixes a run on one machine, to the last bit: two fresh processes print the same plan
and physics digests, and another instruction other digests (README, reproducibility)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

pytestmark = pytest.mark.slow


def digests(text: str, seed: int) -> dict[str, str]:
    command = ["plan", "--scene", "tabletop", "--json", "--seed", str(seed), text]
    out = subprocess.run(
        [sys.executable, "-m", "nlmanip", *command],
        capture_output=True,
        text=True,
        timeout=300,
    )
    data = json.loads(out.stdout)
    assert out.returncode == 0, data["error"] or data["simulation"]["failure"]
    return data["digests"]  # type: ignore[no-any-return]


def test_the_same_seed_gives_the_same_plan_and_physics_in_a_fresh_process() -> None:
    first, again = digests("take the spray", 1), digests("take the spray", 1)
    assert first == again
    assert len(first["plan"]) == 16 and len(first["physics"]) == 16
    other = digests("take the bottle", 1)
    assert other["plan"] != first["plan"] and other["physics"] != first["physics"]
