"""Sessions on disk: one file per instruction, atomic, listed, shown, replayed."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from nlmanip.sessions import UnknownSession, create, list_sessions, open_session

NLMANIP = [sys.executable, "-m", "nlmanip"]


def test_a_session_records_each_instruction_in_its_own_file(tmp_path: Path) -> None:
    s = create(tmp_path, "tabletop")
    first = s.append("take the spray", 0, {"simulation": {"success": True}, "error": None})
    second = s.append(
        "take the hammer", 0, {"simulation": None, "error": {"type": "GroundingError"}}
    )
    assert (first.name, second.name) == ("0001.json", "0002.json")
    assert [e["text"] for e in s.entries()] == ["take the spray", "take the hammer"]
    assert s.to_json()["instructions"] == 2 and s.to_json()["succeeded"] == 1
    # nothing half-written is left next to them
    assert sorted(p.name for p in s.folder.iterdir()) == ["0001.json", "0002.json", "session.json"]


def test_sessions_are_listed_and_opened_by_id(tmp_path: Path) -> None:
    a = create(tmp_path, "tabletop")
    b = create(tmp_path, "kitchen")
    assert [s.id for s in list_sessions(tmp_path)] == sorted([a.id, b.id])
    assert open_session(tmp_path, b.id).scene == "kitchen"
    with pytest.raises(UnknownSession, match=a.id):
        open_session(tmp_path, "19990101-000000")


def test_the_cli_lists_and_shows_sessions(tmp_path: Path) -> None:
    s = create(tmp_path, "tabletop")
    s.append("use the drill", 3, {"simulation": {"success": True}, "error": None})
    env = {**os.environ, "NLMANIP_SESSIONS": str(tmp_path)}
    out = subprocess.run(
        [*NLMANIP, "sessions", "list", "--json"], capture_output=True, text=True, env=env
    )
    assert json.loads(out.stdout) == [s.to_json()]
    out = subprocess.run(
        [*NLMANIP, "sessions", "show", s.id, "--json"], capture_output=True, text=True, env=env
    )
    assert json.loads(out.stdout)["entries"][0]["seed"] == 3
    out = subprocess.run(
        [*NLMANIP, "sessions", "show", "nope"], capture_output=True, text=True, env=env
    )
    assert out.returncode == 2 and "no session 'nope'" in out.stderr


@pytest.mark.slow
def test_replay_runs_the_instructions_again(tmp_path: Path) -> None:
    from nlmanip.pipeline import Pipeline

    pipe = Pipeline()
    try:
        result = pipe.execute("take the spray", "tabletop", seed=0)
    finally:
        pipe.close()
    s = create(tmp_path, "tabletop")
    s.append("take the spray", 0, result.to_json())
    env = {**os.environ, "NLMANIP_SESSIONS": str(tmp_path)}
    out = subprocess.run(
        [*NLMANIP, "sessions", "replay", s.id, "--json"],
        capture_output=True, text=True, env=env, timeout=300,
    )  # fmt: skip
    rows = json.loads(out.stdout)
    assert out.returncode == 0 and rows[0]["same"] and rows[0]["replayed"] == "succeeded"
