"""The TUI in a real terminal: `scripts/tui_walkthrough.py` types a new user's first minutes
into tmux and checks every screen (no traceback, each step's words, exit 0 at Ctrl+Q)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow
SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "tui_walkthrough.py"


def _terminals() -> bool:
    """Whether this machine can open a pseudo-terminal, which tmux needs: a container without
    /dev/pts cannot ("fork failed: No such device")."""
    try:
        parent, child = os.openpty()
    except OSError:
        return False
    os.close(parent)
    os.close(child)
    return True


@pytest.mark.skipif(not _terminals(), reason="no pseudo-terminals here (no /dev/pts) for tmux")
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
