"""`nlmanip grasp --object NAME --task pick|use --json [--seed N]` exactly as CONTRACT.md says."""

from __future__ import annotations

import json
import subprocess
import sys

NLMANIP = [sys.executable, "-m", "nlmanip"]


def grasp(*args: str) -> tuple[int, dict]:  # type: ignore[type-arg]
    out = subprocess.run([*NLMANIP, "grasp", *args], capture_output=True, text=True, timeout=120)
    assert "Traceback" not in out.stderr, out.stderr
    return out.returncode, json.loads(out.stdout)


def test_grasp_json_shape() -> None:
    code, data = grasp("--object", "drill", "--task", "use", "--json", "--seed", "1")
    assert code == 0
    assert set(data) >= {
        "object", "task", "hand", "friction", "frame", "contacts", "epsilon", "regions", "time_s"
    }  # fmt: skip
    assert (data["object"], data["task"], data["frame"]) == ("drill", "use", "object")
    assert data["hand"] == "dlr_hit_ii" and data["friction"] == 0.5
    assert data["epsilon"] > 0 and data["time_s"] > 0
    fingers = [c["finger"] for c in data["contacts"]]
    assert "index" in fingers and len(set(fingers)) == len(fingers)
    for c in data["contacts"]:
        assert set(c) == {"finger", "position", "normal", "label"}
        assert len(c["position"]) == 3 and len(c["normal"]) == 3 and c["label"] in "FAE"
    assert {c["finger"]: c["label"] for c in data["contacts"]}["index"] == "A"
    assert [r["finger"] for r in data["regions"]] == fingers
    assert all(r["points"] >= 1 for r in data["regions"])


def test_synonyms_name_objects() -> None:
    code, data = grasp("--object", "spray", "--task", "pick", "--json")
    assert code == 0 and data["object"] == "spray_bottle"
    assert {c["label"] for c in data["contacts"]} == {"F"}


def test_unknown_object_lists_the_known_ones() -> None:
    code, data = grasp("--object", "hammer", "--task", "use", "--json")
    assert code == 2
    assert data["error"]["type"] == "UnknownObject"
    assert "drill" in data["error"]["candidates"] and "drill" in data["error"]["message"]


def test_unknown_task_lists_the_tasks() -> None:
    code, data = grasp("--object", "drill", "--task", "throw", "--json")
    assert code == 2
    assert data["error"]["type"] == "UnknownTask"
    assert data["error"]["candidates"] == ["pick", "use"]


def test_no_grasp_exits_3_and_says_why() -> None:
    # without friction no five-finger grasp can be in force closure (it needs seven contacts)
    code, data = grasp("--object", "drill", "--task", "use", "--friction", "0", "--json")
    assert code == 3
    assert data["error"]["type"] == "NoGraspFound"
    assert "force-closure" in data["error"]["message"]
