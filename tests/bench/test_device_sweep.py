"""The device sweep turns each device where it stands, every 30°, and uses it — here with the
runs scripted (a real sweep is `nlmanip bench --device-sweep`, part of `make bench`)."""

from __future__ import annotations

import math
from typing import Any

from nlmanip.benchmark import sweep
from nlmanip.instruction import InstructionResult
from nlmanip.pipeline import Pipeline
from nlmanip.recovery import Attempt
from nlmanip.stages.simulate import SimulationOutcome


class Scripted(Pipeline):
    """The real scenes; `execute` records what it was asked and succeeds below 90°."""

    def __init__(self) -> None:
        super().__init__()
        self.asked: list[tuple[str, Any]] = []

    def execute(self, text: str, scene: Any, seed: int = 0, **kw: Any) -> InstructionResult:
        self.asked.append((text, scene))
        device = next(
            o
            for o in scene
            if (o.name in sweep.INSTRUCTIONS and o.name in text)
            or (o.name == "spray_bottle" and "spray" in text)
        )
        yaw = math.degrees(device.pose.yaw_rad) % 360
        ok = yaw < 89
        sim = SimulationOutcome(ok, None if ok else "trigger not pressed: …", {}, {}, None,
                                ok, None)  # fmt: skip
        return InstructionResult(
            text, scene.name, simulation=sim, attempts=(Attempt(1, None, sim),)
        )


def test_each_device_is_turned_every_30_degrees_and_judged_against_the_target() -> None:
    pipe = Scripted()
    runs = sweep.device_sweep(pipe, "tabletop")
    devices = sorted({r.device for r in runs})
    assert devices == ["drill_1", "spray_bottle_1"] and len(runs) == 24
    base = pipe.scene("tabletop")
    for _, scene in pipe.asked:  # only the device moved, and only about its own axis
        for obj in scene:
            if obj.id not in devices:
                assert obj.pose == base.get(obj.id).pose
            else:
                assert obj.pose.position == base.get(obj.id).pose.position
    data = sweep.report(runs)
    spray = data["devices"]["spray_bottle_1"]
    assert spray == {"runs": 12, "succeeded": 3, "first_attempt": 3, "target": 11,
                     "meets_target": False}  # fmt: skip
    assert "3/12 (first attempt 3), target 11/12  — missed" in sweep.to_text(data)
    pipe.close()
