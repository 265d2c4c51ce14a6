"""The TUI in a real terminal: `scripts/tui_walkthrough.py` types a new user's first minutes
into tmux and checks every screen (no traceback, each step's words, exit 0 at Ctrl+Q)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow
SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "tui_walkthrough.py"


def test_a_new_users_walkthrough_in_tmux_shows_the_expected_screens(tmp_path: Path) -> None:
    out = tmp_path / "screens"
    run = subprocess.run(
        [sys.executable, str(SCRIPT), "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert run.returncode == 0, run.stderr[-4000:]
    shots = sorted(out.glob("*.txt"))
    assert len(shots) >= 15 and not any("Traceback" in s.read_text() for s in shots)
