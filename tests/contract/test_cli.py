"""The command line exactly as CONTRACT.md fixes it (run as a subprocess, like outside checks)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from eval_paths import EVAL

NLMANIP = [sys.executable, "-m", "nlmanip"]


def run(*args: str, stdin: str | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [*NLMANIP, *args], input=stdin, capture_output=True, text=True, timeout=120
    )


def test_parse_jsonl_writes_one_object_per_line_in_order() -> None:
    lines = [
        "take the spray",
        json.dumps(
            {"id": "p9", "text": "Take the mug that is behind the plate and put it on the tray"}
        ),
        "{not json",
        "",
        json.dumps({"id": 7}),
        "go to the kitchen and put the bottle to the left of the tray",
        "word " * 80,
        "asdf the spray",
        "tkae the cup",
    ]
    out = run("parse", "--jsonl", stdin="\n".join(lines) + "\n")
    assert out.returncode == 0, out.stderr
    records = [json.loads(line) for line in out.stdout.splitlines()]
    assert len(records) == len(lines)
    for record in records:
        assert set(record) >= {"id", "text", "clauses", "ignored", "tree", "error"}
    assert records[0]["clauses"][0] == {
        "action": "take", "category": "pick_and_place", "active": "spray", "active_attributes": [],
        "passive": None, "passive_attributes": [], "relation": None, "relation_role": None,
    }  # fmt: skip
    assert records[1]["id"] == "p9"
    assert records[1]["clauses"][0]["active_locate"] == {"relation": "behind", "passive": "plate"}
    assert records[1]["tree"].startswith("(")
    assert records[2]["error"]["type"] == "ParseError" and records[2]["clauses"] == []
    assert records[3]["error"]["type"] == "EmptyInput"
    assert records[4]["error"]["type"] == "ParseError" and records[4]["id"] == "7"
    assert records[5]["ignored"] == ["go to the kitchen"]
    assert records[5]["clauses"][0]["relation"] == "left_of"
    assert records[6]["error"]["type"] == "InputTooLong"
    # a word that is no verb is refused by name, never read as a pick
    assert records[7]["clauses"] == [] and records[7]["error"]["type"] == "UnknownVerb"
    assert "'asdf'" in records[7]["error"]["message"]
    assert records[8]["error"]["candidates"][0] == "take"
    assert "did you mean take" in records[8]["error"]["message"]
    assert "Traceback" not in out.stderr


def test_parse_json_and_readable() -> None:
    out = run("parse", "--json", "put the drill to the right of the spray")
    record = json.loads(out.stdout)
    assert out.returncode == 0 and record["error"] is None
    assert record["clauses"][0]["relation"] == "right_of"
    readable = run("parse", "put the drill to the right of the spray")
    assert "right_of" in readable.stdout and "(V_GOAL put)" in readable.stdout


def test_bad_input_exits_2_with_a_typed_message_and_no_traceback() -> None:
    out = run("parse", "🙂")
    assert out.returncode == 2
    assert "EmptyInput" in out.stderr and "Traceback" not in out.stderr
    out = run("parse", "--json", "the red cup")
    assert out.returncode == 2 and json.loads(out.stdout)["error"]["type"] == "NoActionFound"


def test_plugins_lists_the_builtin_parser() -> None:
    out = run("plugins", "--json")
    report = json.loads(out.stdout)
    assert {
        "kind": "parser",
        "name": "nltk",
        "plugin": "parser_nltk",
        "selected": True,
    }.items() <= next(c for c in report["components"] if c["name"] == "nltk").items()
    assert "parser_nltk" in run("plugins").stdout


def test_objects_json_matches_the_contract() -> None:
    rows = json.loads(run("objects", "--json").stdout)
    names = {r["name"] for r in rows}
    assert {"spray_bottle", "drill", "tray", "mug", "plate", "bottle"} <= names
    assert "scenes" not in names
    for r in rows:
        assert set(r) == {"name", "kind", "validated", "points", "labels"}
        assert set(r["labels"]) == {"A", "E", "F"}


def test_eval_parse_prints_field_accuracy(tmp_path: Path) -> None:
    out = run("eval", "parse", str(EVAL / "paper_instructions.jsonl"), "--json")
    report = json.loads(out.stdout)
    assert report["all"]["record_exact"] == 1.0
    assert set(report["all"]["accuracy"]) >= {
        "category",
        "active",
        "passive",
        "relation",
        "relation_role",
    }
    text = run("eval", "parse", str(EVAL / "dev_external.jsonl")).stdout
    assert "record exact" in text


def test_environment_moves_the_object_database(tmp_path: Path) -> None:
    db = tmp_path / "db" / "cup"
    db.mkdir(parents=True)
    (db / "object.yaml").write_text("name: cup\nkind: container\n")
    out = subprocess.run(
        [*NLMANIP, "objects", "--json"],
        capture_output=True,
        text=True,
        env={**__import__("os").environ, "NLMANIP_OBJECTDB": str(tmp_path / "db")},
        timeout=60,
    )
    assert [r["name"] for r in json.loads(out.stdout)] == ["cup"]


def test_readable_parse_of_an_instruction_with_no_clause_prints_the_heading() -> None:
    """Found by the CLI fuzzer: 'PICK' parses to no clause, and the table sizing crashed."""
    out = run("parse", "PICK")
    assert out.returncode == 0, out.stderr
    assert "Traceback" not in out.stderr and "action" in out.stdout
