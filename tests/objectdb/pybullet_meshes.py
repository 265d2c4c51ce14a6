"""Meshes nobody here made: objects that ship inside pybullet's `pybullet_data`, imported as a
user would (`nlmanip objects add`, `labels accept`) into a copy of the object database and
stood in the tabletop among its objects.

Each entry gives only what a user reads off the mesh's own URDF or the object itself: the
URDF's scale, the up axis of a y-up mesh, a name one can say, a kind. Nothing is tuned to make
a grasp work. `python tests/objectdb/pybullet_meshes.py` imports them all and runs "take the
X" and "put the X on the tray" in physics, printing one line per run; its arguments are the
layout seeds to run (default 0).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
NLMANIP = [str(ROOT / ".venv" / "bin" / "nlmanip")]


@dataclass(frozen=True)
class Mesh:
    """One `pybullet_data` mesh and how a user imports it."""

    path: str  # relative to pybullet_data.getDataPath()
    name: str
    kind: str
    scale: str = "1"  # as the mesh's URDF says
    up: str = "z"

    def add_args(self, data: Path) -> list[str]:
        return [
            "objects", "add", str(data / self.path), "--name", self.name, "--kind", self.kind,
            "--scale", self.scale, "--up", self.up, "--json",
        ]  # fmt: skip


MESHES = (
    Mesh("objects/mug.obj", "tankard", "container"),
    Mesh("duck_vhacd.obj", "duck", "passive", ".05", "y"),  # duck_vhacd.urdf
    Mesh("teddy2_VHACD_CHs.obj", "teddy", "passive", ".1", "y"),  # teddy_vhacd.urdf
    Mesh("lego/lego.obj", "brick", "passive", ".1", "y"),  # lego.urdf
    Mesh("jenga/jenga.obj", "block", "passive", "0.15,0.05,0.03"),  # jenga.urdf
    Mesh("cube.obj", "cube", "passive", ".05"),  # cube_small.urdf
    Mesh("random_urdfs/000/000.obj", "trinket", "passive", ".015"),  # 000.urdf
    Mesh("random_urdfs/001/001.obj", "gadget", "passive", ".015"),  # 001.urdf
)


def data_path() -> Path:
    import pybullet_data

    return Path(pybullet_data.getDataPath())


def copy_database(into: Path) -> Path:
    """The shipped object database, copied so the imports land nowhere else."""
    db = into / "objectdb"
    shutil.copytree(ROOT / "objectdb", db)
    return db


def run(args: list[str], db: Path, timeout_s: float = 600) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "NLMANIP_OBJECTDB": str(db)}
    return subprocess.run(
        [*NLMANIP, *args], capture_output=True, text=True, env=env, timeout=timeout_s
    )


def import_mesh(mesh: Mesh, db: Path) -> dict[str, object]:
    """Import, cluster (the importer proposes labels) and accept: the JSON of `objects add`."""
    added = run(mesh.add_args(data_path()), db)
    if added.returncode != 0:
        raise RuntimeError(f"objects add {mesh.name}: {added.stderr.strip()}")
    accepted = run(["labels", "accept", mesh.name, "--by", "pybullet_data suite"], db)
    if accepted.returncode != 0:
        raise RuntimeError(f"labels accept {mesh.name}: {accepted.stderr.strip()}")
    out: dict[str, object] = json.loads(added.stdout)
    return out


def scene_with(mesh: Mesh, db: Path, seed: int = 0) -> Path:
    """The tabletop's objects and the imported one, all re-placed at random as the bench's
    layouts are (`nlmanip.benchmark.layouts`, layout `MESHES.index(mesh)` of `seed`): no spot
    is chosen by hand, and each mesh meets the others in a layout of its own."""
    from nlmanip.benchmark.layouts import LayoutGenerator
    from nlmanip.geometry import Pose
    from nlmanip.objectdb.catalog import ObjectCatalog
    from nlmanip.scene import SceneObject, load_scene

    catalog = ObjectCatalog.load(db)
    base = load_scene(str(db / "scenes" / "tabletop.yaml"), catalog)
    new = SceneObject(f"{mesh.name}_1", catalog.get(mesh.name), Pose((0.0, 0.0, 0.0)))
    base = replace(base, name=f"tabletop_{mesh.name}", objects=(*base.objects, new))
    scene = LayoutGenerator.of(base).layout(seed, MESHES.index(mesh))
    reach = f"reach: {{min: {scene.reach.min_m}, max: {scene.reach.max_m}}}"
    lines = [f"name: tabletop_{mesh.name}", f"table: {_table(scene)}", reach, "objects:"]
    for o in scene:
        x, y, z = (round(float(v), 4) for v in o.pose.position)
        q = [round(float(v), 6) for v in o.pose.orientation]
        colour = f", color: {o.color}" if o.color else ""
        lines.append(
            f"  - {{id: {o.id}, name: {o.name}, pose: {{position: [{x}, {y}, {z}], "
            f"orientation: {q}}}{colour}}}"
        )
    path = db / "scenes" / f"tabletop_{mesh.name}.yaml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def _table(scene: Any) -> str:
    centre = [float(v) for v in scene.table.center]
    size = [float(v) for v in scene.table.size]
    return f"{{center: {centre}, size: {size}}}"


def plan(text: str, scene: Path, db: Path, seed: int = 0) -> dict[str, object]:
    done = run(["plan", "--scene", str(scene), "--seed", str(seed), "--json", text], db)
    out: dict[str, object] = json.loads(done.stdout)
    return out


def instructions(mesh: Mesh) -> tuple[str, str]:
    return f"take the {mesh.name}", f"put the {mesh.name} on the tray"


def verdict(result: dict[str, object]) -> str:
    sim = result.get("simulation")
    error = result.get("error")
    if isinstance(sim, dict) and sim.get("success"):
        return "ok"
    if isinstance(error, dict):
        return f"{error.get('type')}: {str(error.get('message'))[:160]}"
    return f"failed: {sim.get('failure') if isinstance(sim, dict) else '?'}"


def main(argv: list[str]) -> int:
    """Import every mesh, then per layout seed (the arguments; default 0) run both
    instructions on each: one line per run, then the counts."""
    import tempfile

    seeds = [int(a) for a in argv] or [0]
    db = copy_database(Path(tempfile.mkdtemp(prefix="nlmanip-pb-")))
    for mesh in MESHES:
        added = import_mesh(mesh, db)
        print(f"{mesh.name}: imported, {'; '.join(map(str, added['assumed']))}", flush=True)  # type: ignore[call-overload]
    for seed in seeds:
        ok = [0, 0]
        for mesh in MESHES:
            scene = scene_with(mesh, db, seed)
            for k, text in enumerate(instructions(mesh)):
                said = verdict(plan(text, scene, db))
                ok[k] += said == "ok"
                print(f"  seed {seed} {text}: {said}", flush=True)
        n = len(MESHES)
        print(f"seed {seed}: take {ok[0]}/{n}; put on the tray {ok[1]}/{n}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
