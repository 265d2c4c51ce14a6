"""`nlmanip objects`, `cluster` and `labels` as outside checks run them."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from nlmanip.config import Settings

NLMANIP = [sys.executable, "-m", "nlmanip"]


def run(*args: str, db: Path | None = None) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, **({"NLMANIP_OBJECTDB": str(db)} if db else {})}
    return subprocess.run([*NLMANIP, *args], capture_output=True, text=True, env=env, timeout=180)


def test_objects_json_counts_points_and_labels() -> None:
    rows = {r["name"]: r for r in json.loads(run("objects", "--json").stdout)}
    assert len(rows) >= 12
    drill = rows["drill"]
    assert drill["validated"] and drill["kind"] == "device"
    assert drill["points"] == sum(drill["labels"].values()) > 2000
    assert drill["labels"]["A"] > 0 and drill["labels"]["E"] > 0
    assert rows["plate"]["labels"]["A"] == rows["plate"]["labels"]["E"] == 0


def test_cluster_json_lists_segments_and_timing() -> None:
    out = run("cluster", "drill", "--json")
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    assert report["object"] == "drill" and report["time_s"] < 5
    for s in report["segments"]:
        assert set(s) >= {"id", "points", "proposed", "centroid"} and s["proposed"] in "AEF"
    assert sum(s["points"] for s in report["segments"]) == report["points"]
    assert run("cluster", "power drill", "--json").returncode == 0  # a synonym works too


def test_unknown_object_exits_2_listing_known_ones() -> None:
    out = run("cluster", "banana", "--json")
    assert out.returncode == 2 and "drill" in out.stderr and "Traceback" not in out.stderr


def test_labels_workflow_from_the_command_line(tmp_path: Path) -> None:
    db = tmp_path / "db"
    shutil.copytree(
        Settings.load(environ={}).paths.objectdb,
        db,
        ignore=shutil.ignore_patterns("scenes", "robots"),
    )
    refused = run("labels", "propose", "knife", db=db)
    assert refused.returncode == 2 and "--force" in refused.stderr
    assert run("labels", "propose", "knife", "--force", db=db).returncode == 0
    review = json.loads(
        run("labels", "review", "knife", "--json", "--png", str(tmp_path / "k.png"), db=db).stdout
    )
    assert (tmp_path / "k.png").read_bytes()[:4] == b"\x89PNG"
    seg = review["segments"][0]["id"]
    assert run("labels", "set", "knife", str(seg), "F", db=db).returncode == 0
    assert run("labels", "accept", "knife", "--by", "cli test", db=db).returncode == 0
    rows = {r["name"]: r for r in json.loads(run("objects", "--json", db=db).stdout)}
    assert rows["knife"]["validated"]


def test_objects_add_imports_a_mesh(tmp_path: Path) -> None:
    db = tmp_path / "db"
    db.mkdir()
    mesh = tmp_path / "cube.obj"
    mesh.write_text(
        "v 0 0 0\nv 40 0 0\nv 40 40 0\nv 0 40 0\nv 0 0 40\nv 40 0 40\nv 40 40 40\nv 0 40 40\n"
        "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\n"
        "f 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n"
    )
    out = run(
        "objects",
        "add",
        str(mesh),
        "--name",
        "cube",
        "--kind",
        "passive",
        "--scale",
        "0.001",
        db=db,
    )
    assert out.returncode == 0, out.stderr
    rows = json.loads(run("objects", "--json", db=db).stdout)
    n = rows[0]["points"]
    expected = {"name": "cube", "kind": "passive", "validated": False, "points": n}
    assert rows == [{**expected, "labels": {"A": 0, "E": 0, "F": n}}]
    assert rows[0]["points"] >= 2000
    bad = run(
        "objects", "add", str(tmp_path / "missing.stl"), "--name", "x", "--kind", "tool", db=db
    )
    assert bad.returncode == 2 and "cannot read mesh" in bad.stderr


def test_grasp_on_labels_nobody_validated_warns_and_still_plans(tmp_path: Path) -> None:
    db = tmp_path / "db"
    source = Settings.load().paths.objectdb / "bottle"
    shutil.copytree(source, db / "bottle")
    (db / "scenes").mkdir()
    yaml_path = db / "bottle" / "object.yaml"
    yaml_path.write_text(yaml_path.read_text().replace("validated: true", "validated: false"))
    out = run("grasp", "--object", "bottle", "--task", "pick", "--json", db=db)
    assert out.returncode == 0, out.stderr
    warnings = json.loads(out.stdout)["warnings"]
    assert len(warnings) == 1 and "never validated" in warnings[0]
    assert "nlmanip labels review bottle" in warnings[0]
    text = run("grasp", "--object", "bottle", "--task", "pick", db=db)
    assert text.returncode == 0 and "warning: the A/E/F labels of bottle" in text.stdout
    shipped = run("grasp", "--object", "bottle", "--task", "pick", "--json")
    assert json.loads(shipped.stdout)["warnings"] == []


def test_objects_add_says_what_it_assumed_refuses_overwrites_and_edits_synonyms(
    tmp_path: Path,
) -> None:
    db = tmp_path / "db"
    shutil.copytree(Settings.load().paths.objectdb / "mug", db / "mug")
    (db / "scenes").mkdir()
    cube = tmp_path / "cube.obj"
    cube.write_text(
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
        "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\n"
        "f 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n"
    )
    out = run("objects", "add", str(cube), "--name", "brick", "--kind", "passive",
              "--scale", "0.08,0.04,0.02", "--up", "z", "--json", db=db)  # fmt: skip
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert set(data) >= {"name", "size_m", "mass_kg", "scale", "up", "points", "labels"}
    assert data["size_m"] == pytest.approx([0.08, 0.04, 0.02], abs=1e-5)
    assert data["scale"] == [0.08, 0.04, 0.02] and data["up"] == "z"
    assert sum(data["labels"].values()) == data["points"] > 100
    text = run("objects", "add", str(cube), "--name", "block", "--kind", "passive",
               "--scale", "0.05", db=db)  # fmt: skip
    assert text.returncode == 0 and "size 5.0 × 5.0 × 5.0 cm" in text.stdout
    assert "from the volume" in text.stdout and "up axis z" in text.stdout
    # the shipped mug is not overwritten by accident, and nothing is written
    before = sorted(p.name for p in (db / "mug").iterdir())
    refused = run("objects", "add", str(cube), "--name", "mug", "--kind", "container", db=db)
    assert refused.returncode == 2 and "--replace" in refused.stderr
    assert sorted(p.name for p in (db / "mug").iterdir()) == before
    bad = run("objects", "add", str(cube), "--name", "mug_mass", "--kind", "container",
              "--mass", "-3", db=db)  # fmt: skip
    assert bad.returncode == 2 and not (db / "mug_mass").exists()
    assert run("objects", "synonyms", "brick", "add", "lego brick", db=db).returncode == 0
    assert "lego brick" in yaml_synonyms(db / "brick")
    taken = run("objects", "synonyms", "block", "add", "lego brick", db=db)
    assert taken.returncode == 2 and "already names brick" in taken.stderr
    assert run("objects", "synonyms", "brick", "remove", "lego brick", db=db).returncode == 0
    assert "lego brick" not in yaml_synonyms(db / "brick")


def yaml_synonyms(folder: Path) -> list[str]:
    import yaml

    return list(yaml.safe_load((folder / "object.yaml").read_text()).get("synonyms") or [])
