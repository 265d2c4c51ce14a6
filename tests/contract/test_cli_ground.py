"""`nlmanip ground --scene NAME --json [--seed N] "TEXT"` exactly as CONTRACT.md fixes it."""

from __future__ import annotations

import json
import subprocess
import sys

NLMANIP = [sys.executable, "-m", "nlmanip"]


def ground(*args: str) -> tuple[int, dict]:  # type: ignore[type-arg]
    out = subprocess.run([*NLMANIP, "ground", *args], capture_output=True, text=True, timeout=120)
    assert "Traceback" not in out.stderr, out.stderr
    return out.returncode, json.loads(out.stdout)


def test_ground_json_shape_and_goals() -> None:
    code, data = ground(
        "--scene",
        "tabletop",
        "--json",
        "--seed",
        "3",
        "Take the mug that is behind the plate and put it on the tray",
    )
    assert code == 0 and data["error"] is None
    assert set(data) >= {"text", "scene", "clauses", "grounding", "poses", "goals", "error"}
    assert data["scene"] == "tabletop"
    assert data["grounding"] == [
        {"active": "mug_1", "passive": None},
        {"active": "mug_1", "passive": "tray_1"},
    ]
    assert set(data["poses"]) == {
        "spray_bottle_1",
        "drill_1",
        "tray_1",
        "plate_1",
        "mug_1",
        "bottle_1",
    }
    for pose in data["poses"].values():
        assert len(pose["position"]) == 3 and len(pose["orientation"]) == 4
    assert data["goals"][0] == []
    goals = data["goals"][1]
    assert goals and all(set(g) == {"pose", "weight"} for g in goals)
    assert [g["weight"] for g in goals] == sorted((g["weight"] for g in goals), reverse=True)
    again = ground(
        "--scene",
        "tabletop",
        "--json",
        "--seed",
        "3",
        "Take the mug that is behind the plate and put it on the tray",
    )[1]
    assert again["goals"] == data["goals"]


def test_ground_errors_exit_2_with_candidates() -> None:
    code, data = ground("--scene", "kitchen", "--json", "take the mug")
    assert code == 2 and data["error"]["type"] == "AmbiguityError"
    assert set(data["error"]["candidates"]) == {"mug_1", "mug_2"}
    code, data = ground("--scene", "tabletop", "--json", "take the banana")
    assert code == 2 and data["error"]["type"] == "GroundingError"
    assert "drill_1" in data["error"]["candidates"]
    code, data = ground("--scene", "nowhere", "--json", "take the mug")
    assert code == 2 and "tabletop" in data["error"]["message"]
    code, data = ground("--scene", "tabletop", "--json", "put the bottle under the tray")
    assert code == 3 and data["error"]["type"] == "NotExecutable"


def test_viewer_option_swaps_left_and_right() -> None:
    _, robot = ground("--scene", "tabletop", "--json", "put the bottle to the left of the plate")
    _, other = ground(
        "--scene",
        "tabletop",
        "--json",
        "--viewer",
        "1.2,0,180",
        "put the bottle to the left of the plate",
    )
    plate_y = robot["poses"]["plate_1"]["position"][1]
    assert robot["goals"][0][0]["pose"]["position"][1] > plate_y
    assert other["goals"][0][0]["pose"]["position"][1] < plate_y
