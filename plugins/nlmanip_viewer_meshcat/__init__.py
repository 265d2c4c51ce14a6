"""Built-in viewer: meshcat, served on 127.0.0.1 only (kind `viewer`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from nlmanip.hookspecs import hookimpl

if TYPE_CHECKING:
    from nlmanip.registry import ComponentRegistry


@hookimpl
def nlmanip_register_components(registry: ComponentRegistry) -> None:
    from nlmanip_viewer_meshcat.viewer import MeshcatViewer

    registry.add_viewer("meshcat", MeshcatViewer)
