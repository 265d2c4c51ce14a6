"""`.ci/run` checks the snapshots, never rewrites them: it refuses to run with the
regenerating switch set (it would make every snapshot test pass whatever it shows)."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_ci_refuses_to_run_while_snapshots_would_be_rewritten() -> None:
    env = {**os.environ, "NLMANIP_UPDATE_SNAPSHOTS": "1"}
    out = subprocess.run(
        ["sh", str(ROOT / ".ci" / "run")], env=env, capture_output=True, text=True, timeout=30
    )
    assert out.returncode == 2
    assert "NLMANIP_UPDATE_SNAPSHOTS" in out.stderr and out.stdout == ""
