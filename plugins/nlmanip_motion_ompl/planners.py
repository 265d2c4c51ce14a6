"""The two motion planners: integrated (the paper's) and decoupled (what it argues against).

Both plan in a warm worker process (`nlmanip_motion_ompl.worker`); `in_process=True` plans in
the caller's process instead (for debugging and profiling — OMPL then holds the caller's GIL).
"""

from __future__ import annotations

from collections.abc import Mapping

from nlmanip.scene import Scene
from nlmanip.stages.motion import MotionPlan, MotionPlanner, MotionRequest
from nlmanip_motion_ompl.worker import PlannerWorker


class _WorkerPlanner(MotionPlanner):
    strategy = ""

    def __init__(self, context: object = None, in_process: bool = False) -> None:
        super().__init__(context)
        self.in_process = in_process
        self._worker = PlannerWorker(self.strategy)
        self._local: object = None

    def plan(self, request: MotionRequest) -> MotionPlan:
        if self.in_process:
            from nlmanip_motion_ompl.solve import Solver

            if self._local is None:
                self._local = Solver(self.strategy)
            assert isinstance(self._local, Solver)
            return self._local.solve(request)
        return self._worker.call(request)

    def warm_up(self, components: Mapping[str, str], scene: Scene | None = None) -> None:
        if not self.in_process:
            self._worker.warm_up(components, scene)

    def close(self) -> None:
        self._worker.close()
        if self._local is not None:
            from nlmanip_motion_ompl.solve import Solver

            assert isinstance(self._local, Solver)
            self._local.close()


class IntegratedPlanner(_WorkerPlanner):
    """Grasp and motion together: capability-map approaches → ICR grasp each → IK → RRTConnect."""

    name = "integrated"
    strategy = "integrated"


class DecoupledPlanner(_WorkerPlanner):
    """Baseline: a precomputed grasp database, IK per grasp, then RRTConnect; next on failure."""

    name = "decoupled"
    strategy = "decoupled"
