"""Built-in simulator: robot worlds and physical execution in pybullet (kind `simulator`), and
grasps tried on the hand alone (kind `grasp_checker`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from nlmanip.hookspecs import hookimpl

if TYPE_CHECKING:
    from nlmanip.registry import ComponentRegistry


@hookimpl
def nlmanip_register_components(registry: ComponentRegistry) -> None:
    from nlmanip_sim_pybullet.grasp_check import PybulletGraspChecker
    from nlmanip_sim_pybullet.simulator import PybulletSimulator

    registry.add_simulator("pybullet", PybulletSimulator)
    registry.add_grasp_checker("pybullet", PybulletGraspChecker)
