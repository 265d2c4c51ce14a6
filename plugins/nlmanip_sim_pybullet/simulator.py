"""`PybulletSimulator`: builds `PybulletWorld`s and executes motion plans in their physics."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from nlmanip.scene import Scene
from nlmanip.stages.hand import Hand
from nlmanip.stages.simulate import (
    ProgressReport,
    RobotState,
    RobotWorld,
    SimulationOutcome,
    Simulator,
)


class PybulletSimulator(Simulator):
    """pybullet physics (DIRECT): friction-only grasps, position-controlled joints."""

    name = "pybullet"

    def world(self, scene: Scene, hand: Hand, cache_dir: Any) -> RobotWorld:
        from nlmanip_sim_pybullet.world import PybulletWorld  # pybullet loads on first use

        return PybulletWorld(scene, hand, Path(cache_dir))

    def execute(
        self,
        world: RobotWorld,
        plan: Any,
        start: RobotState | None = None,
        should_stop: Callable[[], bool] | None = None,
        progress: ProgressReport | None = None,
    ) -> SimulationOutcome:
        from nlmanip_sim_pybullet.execute import execute
        from nlmanip_sim_pybullet.world import PybulletWorld

        assert isinstance(world, PybulletWorld)
        return execute(world, plan, start, should_stop, progress)
