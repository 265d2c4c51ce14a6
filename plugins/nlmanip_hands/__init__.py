"""Built-in hands plugin: the paper's five-finger hand and two others (registry kind `hand`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from nlmanip.hookspecs import hookimpl

if TYPE_CHECKING:
    from nlmanip.registry import ComponentRegistry


@hookimpl
def nlmanip_register_components(registry: ComponentRegistry) -> None:
    from nlmanip_hands.models import DlrHitHand, ParallelJawGripper, ThreeFingerHand

    registry.add_hand("dlr_hit_ii", DlrHitHand)
    registry.add_hand("three_finger", ThreeFingerHand)
    registry.add_hand("parallel_jaw", ParallelJawGripper)
