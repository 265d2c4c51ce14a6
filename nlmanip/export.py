"""`--export DIR`: a motion plan as files a real robot or another simulator can replay.

`trajectory.csv` has one row per waypoint: the phase, time from the plan's start [s], the
arm's joint angles [rad] and the hand command; `plan.json` the phases with their hand poses
(world frame), the fingers' joint targets for the command and the grasps. Both are written
atomically.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

from nlmanip.atomic import write_atomic
from nlmanip.stages.motion import MotionPlan


def export_plan(
    plan: MotionPlan, folder: Path, joint_names: tuple[str, ...] | None = None
) -> list[Path]:
    """Write `trajectory.csv` and `plan.json` into `folder`; returns the files written."""
    folder.mkdir(parents=True, exist_ok=True)
    n = plan.steps[0].trajectory.waypoints_rad.shape[1] if plan.steps else 7
    names = joint_names or tuple(f"joint{i + 1}" for i in range(n))
    buffer = io.StringIO()
    writer = csv.writer(buffer)
    writer.writerow(["phase", "t_s", *[f"{j}_rad" for j in names], "hand"])
    offset = 0.0
    for step in plan.steps:
        for t, q in zip(step.trajectory.times_s, step.trajectory.waypoints_rad, strict=True):
            writer.writerow([step.phase, f"{offset + t:.4f}", *[f"{v:.6f}" for v in q], step.hand])
        offset += step.trajectory.duration_s
    write_atomic(folder / "trajectory.csv", buffer.getvalue())
    phases = []
    for step in plan.steps:
        phases.append(
            {
                "phase": step.phase,
                "clause": step.clause,
                "object": step.object_id,
                "hand": step.hand,
                # the fingers' targets for the command: a pre-shape for an `open` approach,
                # the shape they open to for a `release`
                "hand_joints_rad": (
                    {f: [round(v, 5) for v in q] for f, q in step.hand_q.items()}
                    if step.hand_q
                    else None
                ),
                "duration_s": round(step.trajectory.duration_s, 4),
                "hand_pose_world": step.hand_pose_world.to_json() if step.hand_pose_world else None,
                "grasp": step.grasp.to_json() if step.grasp else None,
                "goal": dict(step.goal) if step.goal else None,
            }
        )
    body = {"planner": plan.planner, "planning_s": round(plan.planning_s, 4), "phases": phases}
    write_atomic(folder / "plan.json", json.dumps(body, indent=1) + "\n")
    return [folder / "trajectory.csv", folder / "plan.json"]
