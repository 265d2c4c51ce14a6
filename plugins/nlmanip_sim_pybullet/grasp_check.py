"""`PybulletGraspChecker`: a grasp tried on the hand alone, in a pybullet client of its own.

The hand closes on the object as the executor's does (`grasp_trial.Trial`: on the object
held in place, or standing on the plane it stands on), then gravity pulls on it from six
directions in turn, or the way it will pull when the grasp is used and a little either side
of it — the loads a carried object meets when the arm turns it. The grasp holds when the
object's frame moved less than `grasp_trial.SLIP_M` in the hand over all of them and two
parts of the hand still touch it.

Verdicts are cached per object geometry, hand and grasp (in memory, and as small JSON files
under the cache folder), so a grasp the planner proposes again costs nothing.
"""

from __future__ import annotations

import hashlib
import json
import time
from pathlib import Path

import numpy as np

from nlmanip.atomic import write_atomic
from nlmanip.objectdb.catalog import ObjectEntry
from nlmanip.stages.grasp import Grasp, SupportPlane
from nlmanip.stages.grasp_check import GraspCheckContext, GraspChecker, GraspVerdict
from nlmanip.stages.hand import Hand, HandModel
from nlmanip.stages.hand_urdf import hand_urdf
from nlmanip_sim_pybullet.grasp_trial import Direction, Trial

#: The loads in free space, in the hand frame: gravity along each axis, both ways.
EVERY_SIDE: dict[str, Direction] = {
    "-z": (0.0, 0.0, -1.0), "+z": (0.0, 0.0, 1.0), "-x": (-1.0, 0.0, 0.0),
    "+x": (1.0, 0.0, 0.0), "-y": (0.0, -1.0, 0.0), "+y": (0.0, 1.0, 0.0),
}  # fmt: skip
#: A grasp that will be used with gravity one way is also loaded this far either side of it,
#: as a carried object is when the arm swings and stops [deg].
SWAY_DEG = 10.0
#: Part of the cache key: a change to how grasps are tried invalidates old verdicts.
TRIAL_VERSION = "6"


class PybulletGraspChecker(GraspChecker):
    """The hand alone closes on the object in pybullet; gravity then pulls it several ways."""

    name = "pybullet"

    def __init__(self, context: GraspCheckContext | None = None) -> None:
        super().__init__(context)
        self._verdicts: dict[str, GraspVerdict] = {}

    def check(
        self,
        grasp: Grasp,
        entry: ObjectEntry,
        hand: Hand,
        down_hand: tuple[float, float, float] | None = None,
        support: SupportPlane | None = None,
    ) -> GraspVerdict:
        loads = EVERY_SIDE if down_hand is None else _swaying(down_hand)
        key = _key(grasp, entry, hand.spec, loads, support)
        if key in self._verdicts:
            return self._verdicts[key]
        stored = self._stored(key)
        if stored is not None:
            self._verdicts[key] = stored
            return stored
        started = time.perf_counter()
        trial = Trial(grasp, entry, hand.spec, self._urdf(hand.spec))
        try:
            holds, slip, why, simulated = trial.run(loads, support)
        finally:
            trial.close()
        verdict = GraspVerdict(
            holds, slip, why, len(loads), simulated, time.perf_counter() - started
        )
        self._verdicts[key] = verdict
        self._store(key, verdict)
        return verdict

    # --- the cache ------------------------------------------------------------------------------

    def _folder(self) -> Path | None:
        return None if self.context is None else self.context.cache_dir / "grasp_checks"

    def _stored(self, key: str) -> GraspVerdict | None:
        folder = self._folder()
        path = None if folder is None else folder / f"{key}.json"
        if path is None or not path.is_file():
            return None
        try:
            data = json.loads(path.read_text())
            return GraspVerdict(
                bool(data["holds"]), float(data["slip_m"]), data["why"], int(data["trials"]),
                cached=True,
            )  # fmt: skip
        except (OSError, ValueError, KeyError, TypeError):
            return None  # a damaged entry is tried again, and rewritten

    def _store(self, key: str, verdict: GraspVerdict) -> None:
        folder = self._folder()
        if folder is not None:
            # full precision: a verdict read back is the verdict that was found
            exact = {"holds": verdict.holds, "slip_m": verdict.slip_m, "why": verdict.why}
            write_atomic(folder / f"{key}.json", json.dumps({**exact, "trials": verdict.trials}))

    def _urdf(self, spec: HandModel) -> Path:
        text = hand_urdf(spec)
        digest = hashlib.sha256(text.encode()).hexdigest()[:16]
        folder = (self.context.cache_dir if self.context else Path(".cache")) / "robots"
        path = folder / f"hand_{spec.name}_{digest}.urdf"
        if not path.exists():
            write_atomic(path, text)
        return path


def _swaying(down: tuple[float, float, float]) -> dict[str, Direction]:
    """`down` and four directions `SWAY_DEG` either side of it, in the hand frame."""
    d = np.asarray(down, float) / np.linalg.norm(down)
    side = np.cross(d, [1.0, 0.0, 0.0] if abs(d[0]) < 0.9 else [0.0, 1.0, 0.0])
    side /= np.linalg.norm(side)
    other = np.cross(d, side)
    tilt = np.radians(SWAY_DEG)
    out: dict[str, Direction] = {"down": (float(d[0]), float(d[1]), float(d[2]))}
    for name, axis in (("a", side), ("b", -side), ("c", other), ("d", -other)):
        v = np.cos(tilt) * d + np.sin(tilt) * axis
        out[f"down swayed {name}"] = (float(v[0]), float(v[1]), float(v[2]))
    return out


def _key(
    grasp: Grasp,
    entry: ObjectEntry,
    spec: HandModel,
    loads: dict[str, Direction],
    support: SupportPlane | None,
) -> str:
    plane = None
    if support is not None:
        plane = tuple(round(v, 3) + 0.0 for v in (*support.normal_object, support.offset_m))
    text = repr(
        (
            TRIAL_VERSION,
            plane,
            sorted((k, tuple(round(v, 3) for v in d)) for k, d in loads.items()),
            entry.geometry_hash or entry.name,
            entry.mass_kg,
            spec.name,
            grasp.task,
            grasp.hand_pose_object,
            sorted(grasp.joints.items()),
            sorted(grasp.approach_joints.items()),
            sorted(c.finger for c in grasp.contacts),
        )
    )
    return hashlib.sha256(text.encode()).hexdigest()[:24]
