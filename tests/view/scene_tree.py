"""What a meshcat viewer holds, read back through meshcat's own static page: the page replays
the server's scene tree as base64 msgpack commands, the very ones a browser receives."""

from __future__ import annotations

import base64
import re
from typing import Any

import umsgpack

from nlmanip.stages.view import Viewer

_COMMAND = re.compile(r'base64,([A-Za-z0-9+/=]+)"')


def commands(viewer: Viewer) -> list[dict[str, Any]]:
    html = viewer.static_html()
    return [umsgpack.unpackb(base64.b64decode(b)) for b in _COMMAND.findall(html)]


def paths(viewer: Viewer, kind: str = "set_object") -> set[str]:
    """Paths (without the `/meshcat` root) that hold a command of `kind`."""
    return {c["path"].removeprefix("/meshcat") for c in commands(viewer) if c["type"] == kind}


def animation(viewer: Viewer) -> dict[str, dict[str, Any]]:
    """The animation set last: path → its clip (fps and tracks)."""
    found = [c for c in commands(viewer) if c["type"] == "set_animation"]
    assert found, "no animation is set"
    return {a["path"].removeprefix("/meshcat"): a["clip"] for a in found[-1]["animations"]}
