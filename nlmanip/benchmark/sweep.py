"""The device sweep (`nlmanip bench --device-sweep`): each device of a scene turned where it
stands, every 30°, and used — the measure of device use from any pose.

Only the device turns: everything else stays where the scene has it, and each yaw is one run
of `Pipeline.execute` (with its observe-and-replan attempts), so a success here is what
`nlmanip plan` would report for that scene.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from nlmanip.geometry import Pose, quaternion_from_yaw

if TYPE_CHECKING:
    from nlmanip.pipeline import Pipeline

#: What each device is asked to do; another device is asked to "use the <name>".
INSTRUCTIONS = {"spray_bottle": "clean with the spray", "drill": "use the drill"}
YAWS_DEG = tuple(range(0, 360, 30))
#: The issue's bar: at least this share of the yaws per device.
TARGET = 11 / 12


@dataclass(frozen=True)
class SweepRun:
    """One device at one yaw [deg]: whether the run succeeded, on its first attempt, and
    why not."""

    device: str
    yaw_deg: int
    instruction: str
    success: bool
    first_attempt: bool
    attempts: int
    failure: str | None

    def to_json(self) -> dict[str, Any]:
        return {
            "device": self.device,
            "yaw_deg": self.yaw_deg,
            "instruction": self.instruction,
            "success": self.success,
            "first_attempt_success": self.first_attempt,
            "attempts": self.attempts,
            "failure": self.failure,
        }


def device_sweep(
    pipe: Pipeline, scene_name: str = "tabletop", seed: int = 0, attempts: int = 3
) -> list[SweepRun]:
    """Every device of `scene_name` at every yaw of `YAWS_DEG`, where it stands."""
    scene = pipe.scene(scene_name)
    runs = []
    for obj in (o for o in scene if o.entry.kind == "device"):
        text = INSTRUCTIONS.get(obj.name, f"use the {obj.name.replace('_', ' ')}")
        for yaw in YAWS_DEG:
            pose = Pose(obj.pose.position, quaternion_from_yaw(math.radians(yaw)))
            result = pipe.execute(text, scene.with_pose(obj.id, pose), seed, attempts=attempts)
            sim = result.simulation
            success = result.error is None and sim is not None and sim.success
            first = bool(result.attempts) and result.attempts[0].succeeded
            failure = None
            if not success:
                failure = result.error.message if result.error else sim.failure if sim else None
            runs.append(SweepRun(obj.id, yaw, text, success, first, len(result.attempts), failure))
    return runs


def report(runs: list[SweepRun]) -> dict[str, Any]:
    """Per device: successes (final and first attempt) out of its yaws, against `TARGET`."""
    devices: dict[str, Any] = {}
    for run in runs:
        d = devices.setdefault(run.device, {"runs": 0, "succeeded": 0, "first_attempt": 0})
        d["runs"] += 1
        d["succeeded"] += run.success
        d["first_attempt"] += run.first_attempt
    for d in devices.values():
        d["target"] = math.ceil(TARGET * d["runs"])
        d["meets_target"] = d["succeeded"] >= d["target"]
    return {"devices": devices, "runs": [r.to_json() for r in runs]}


def to_text(data: dict[str, Any]) -> str:
    lines = ["device sweep: each device turned where it stands, every 30°"]
    for device, d in data["devices"].items():
        lines.append(
            f"  {device:<16} {d['succeeded']}/{d['runs']} (first attempt {d['first_attempt']}),"
            f" target {d['target']}/{d['runs']}{'' if d['meets_target'] else '  — missed'}"
        )
    for r in data["runs"]:
        if not r["success"]:
            lines.append(f"  {r['device']:<16} {r['yaw_deg']:>3}°  {r['failure']}")
    return "\n".join(lines)
