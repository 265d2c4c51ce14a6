"""Built-in spatial model plugin: semantic fields as Gaussians in the viewer's frame (§3.3)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from nlmanip.hookspecs import hookimpl

if TYPE_CHECKING:
    from nlmanip.registry import ComponentRegistry


@hookimpl
def nlmanip_register_components(registry: ComponentRegistry) -> None:
    from nlmanip_spatial_gaussian.fields import GaussianSpatialModel

    registry.add_spatial_model("gaussian", GaussianSpatialModel)
