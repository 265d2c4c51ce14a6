"""Meshes nobody here made: objects that ship inside pybullet's `pybullet_data`, imported as a
user would (`nlmanip objects add`, `labels accept`) into a copy of the object database and
stood in the tabletop among its objects.

Each entry gives only what a user reads off the mesh's own URDF or the object itself: the
URDF's scale, the up axis of a y-up mesh, a name one can say, a kind. Nothing is tuned to make
a grasp work. `python tests/objectdb/pybullet_meshes.py` imports them all and runs "take the
X" and "put the X on the tray" in physics, printing one line per run.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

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


def free_spot(db: Path) -> tuple[float, float]:
    """The point of the bench layouts' reach box farthest from every object standing in the
    tabletop (their clouds' footprints): where a person would set a new thing down."""
    import numpy as np

    from nlmanip.benchmark.layouts import ReachBox
    from nlmanip.objectdb.catalog import ObjectCatalog
    from nlmanip.objectdb.ply import read_ply
    from nlmanip.scene import load_scene

    scene = load_scene(str(db / "scenes" / "tabletop.yaml"), ObjectCatalog.load(db))
    taken = np.vstack(
        [o.pose.apply(read_ply(o.entry.require_cloud()).points_object)[:, :2] for o in scene]
    )
    box = ReachBox()
    xs, ys = np.meshgrid(
        np.arange(box.x_min_m, box.x_max_m, 0.01),
        np.arange(-box.y_abs_max_m, box.y_abs_max_m, 0.01),
    )
    spots = np.column_stack([xs.ravel(), ys.ravel()])
    gap = np.min(np.linalg.norm(spots[:, None, :] - taken[None, ::7, :], axis=2), axis=1)
    x, y = spots[int(np.argmax(gap))]
    return round(float(x), 2), round(float(y), 2)


def scene_with(mesh: Mesh, db: Path) -> Path:
    """The tabletop with the imported object standing at its `free_spot`."""
    x, y = free_spot(db)
    text = (db / "scenes" / "tabletop.yaml").read_text(encoding="utf-8")
    text = text.replace("name: tabletop", f"name: tabletop_{mesh.name}", 1)
    text += (
        f"  - id: {mesh.name}_1\n    name: {mesh.name}\n"
        f"    pose: {{position: [{x}, {y}, 0.0], orientation: [0, 0, 0, 1]}}\n"
    )
    path = db / "scenes" / f"tabletop_{mesh.name}.yaml"
    path.write_text(text, encoding="utf-8")
    return path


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


def main() -> int:
    import tempfile

    work = Path(tempfile.mkdtemp(prefix="nlmanip-pb-"))
    db = copy_database(work)
    ok = {0: 0, 1: 0}
    for mesh in MESHES:
        added = import_mesh(mesh, db)
        print(f"{mesh.name}: imported, {added.get('assumed', added.get('size_cm'))}", flush=True)
        scene = scene_with(mesh, db)
        for k, text in enumerate(instructions(mesh)):
            said = verdict(plan(text, scene, db))
            ok[k] += said == "ok"
            print(f"  {text}: {said}", flush=True)
    print(f"take: {ok[0]}/{len(MESHES)}; put on the tray: {ok[1]}/{len(MESHES)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
