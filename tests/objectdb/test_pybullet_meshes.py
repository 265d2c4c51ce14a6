"""Meshes nobody here made, imported as a user would: the eight `pybullet_data` objects of
`pybullet_meshes.MESHES` import with the flags their own URDFs imply, cluster, are accepted,
and each has a force-closure pick grasp that keeps off E. Whether they are then taken and put
on the tray in physics is measured by `python tests/objectdb/pybullet_meshes.py` (issue 23's
target is 7 of 8; see the README's "Bring your own objects")."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from pybullet_meshes import MESHES, copy_database, import_mesh, run

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def db(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return copy_database(tmp_path_factory.mktemp("pybullet_meshes"))


@pytest.mark.parametrize("mesh", MESHES, ids=[m.name for m in MESHES])
def test_a_pybullet_mesh_imports_and_has_a_pick_grasp(mesh, db: Path) -> None:  # type: ignore[no-untyped-def]
    added = import_mesh(mesh, db)
    assumed = " ".join(str(a) for a in added["assumed"])  # type: ignore[union-attr]
    assert f"up axis {mesh.up}" in assumed and "cm" in assumed, assumed
    grasped = run(["grasp", "--object", mesh.name, "--task", "pick", "--json"], db)
    assert grasped.returncode == 0, grasped.stderr
    grasp = json.loads(grasped.stdout)
    assert grasp["epsilon"] > 0, "not force closure"
    assert all(c["label"] != "E" for c in grasp["contacts"]), grasp["contacts"]
    listed = json.loads(run(["objects", "--json"], db).stdout)
    entry = next(o for o in listed if o["name"] == mesh.name)
    assert entry["validated"], entry
