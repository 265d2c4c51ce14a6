"""Built-in clusterer plugin: LCCP segmentation with A/E/F proposals (paper §4.1)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from nlmanip.hookspecs import hookimpl

if TYPE_CHECKING:
    from nlmanip.registry import ComponentRegistry


@hookimpl
def nlmanip_register_components(registry: ComponentRegistry) -> None:
    from nlmanip_clusterer_lccp.clusterer import LccpClusterer

    registry.add_clusterer("lccp", LccpClusterer)
