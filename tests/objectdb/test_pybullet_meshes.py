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


def test_a_cube_beside_the_bottle_is_taken_in_physics(tmp_path: Path) -> None:
    """A 5 cm cube in layout 5 of seed 0 stands beside the bottle and the plate: a bystander
    is in the way of the grasp along each of the capability map's directions, so it is
    taken with one along a family member near them (planned and executed, the end state
    judged)."""
    from pybullet_meshes import plan, scene_with

    cube = next(m for m in MESHES if m.name == "cube")
    db = copy_database(tmp_path)
    import_mesh(cube, db)
    result = plan("take the cube", scene_with(cube, db, 0), db)
    simulation = result["simulation"]
    assert isinstance(simulation, dict) and simulation["success"], (
        result["error"] or simulation["failure"]  # type: ignore[index]
    )
    assert simulation["held"] == "cube_1"
