"""Built-in grasp planners: ICR on the task's graspable area, and a label-blind baseline."""

from __future__ import annotations

from typing import TYPE_CHECKING

from nlmanip.hookspecs import hookimpl

if TYPE_CHECKING:
    from nlmanip.registry import ComponentRegistry


@hookimpl
def nlmanip_register_components(registry: ComponentRegistry) -> None:
    from nlmanip_grasp_icr.planner import IcrGraspPlanner, LabelBlindPlanner

    registry.add_grasp_planner("icr", IcrGraspPlanner)
    registry.add_grasp_planner("label_blind", LabelBlindPlanner)
