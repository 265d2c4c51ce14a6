"""Built-in motion planners (kind `motion`): grasp and arm motion planned together from the
capability map with OMPL's RRTConnect, and the decoupled grasp-database baseline."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from nlmanip.config import Settings
from nlmanip.hookspecs import hookimpl

if TYPE_CHECKING:
    from nlmanip.registry import ComponentRegistry


@hookimpl
def nlmanip_register_components(registry: ComponentRegistry) -> None:
    from nlmanip_motion_ompl.planners import DecoupledPlanner, IntegratedPlanner

    registry.add_motion_planner("integrated", IntegratedPlanner)
    registry.add_motion_planner("decoupled", DecoupledPlanner)


@hookimpl
def nlmanip_prestart(settings: Settings) -> None:
    """The worker of the motion planner `settings` choose, started booting now."""
    from nlmanip_motion_ompl.spawn import prestart

    strategy = settings.component("motion")
    if strategy in ("integrated", "decoupled"):
        prestart(strategy, settings.paths.cache)


@hookimpl
def nlmanip_provision(settings: Settings) -> str:
    """The default hand's capability map: shipped coarse, rebuilt only if the robot changed."""
    from nlmanip.pipeline import Pipeline
    from nlmanip_motion_ompl.capability_store import build_capability_map, load_capability_map

    pipe = Pipeline(settings)
    hand = settings.component("hand")
    found = load_capability_map(pipe, hand)
    if found is not None:
        return f"capability map for {hand}: {found.resolution_m * 100:.0f} cm voxels"
    capability, path = build_capability_map(pipe, hand, workers=os.cpu_count() or 1)
    return f"capability map for {hand} built in {capability.build_s:.0f} s: {path}"
