"""What makes a view readable without this project's source at hand: a legend of the colours
standing beside the table, and the camera framed on the table instead of meshcat's default
(a far-off view of the origin in which the scene fills a fifth of the frame).

meshcat 0.3.2 has no text API in Python, but its browser side draws a `_text` texture (a
256 × 256 canvas, one centred line, shrunk to fit), so each legend line is a plane carrying one.
"""

from __future__ import annotations

import math
from typing import Any

import meshcat.geometry as g
import numpy as np

from nlmanip.scene import Table
from nlmanip.stages.view import LABEL_RGB
from nlmanip_viewer_meshcat.viewer import rgb_hex

#: Each legend line: its colour swatch (RGB, or None) and its words.
LEGEND: tuple[tuple[tuple[float, float, float] | None, str], ...] = (
    (LABEL_RGB[1], "A: action area (pressed)"),
    (LABEL_RGB[2], "E: environment (kept free)"),
    (LABEL_RGB[0], "F: free area (held)"),
    ((0.8, 0.1, 0.1), "field, goals: red = best"),
    ((0.95, 0.45, 0.1), "finger regions, ICR"),
)
LINE_M = 0.06  # the height of one legend line [m]
#: The text planes' width [m]; at 16 px every line fits its 256 px canvas, so none is shrunk
#: and all are the same size.
TEXT_M = 0.8
#: meshcat's default camera's vertical field of view [deg]
FOV_DEG = 75.0
#: The camera looks across the table from the robot's left and above, so the arm does not
#: hide the objects and the robot is in the picture: its direction from the table's centre
#: (world frame).
CAMERA_FROM = np.array([0.3, 1.0, 0.85])
#: How much wider than the table the frame is.
MARGIN = 1.5


def camera_offset(table: Table) -> np.ndarray:
    """Where the camera stands relative to the table's centre (world frame) [m]: far enough
    along `CAMERA_FROM` that the table, with `MARGIN`, spans the view."""
    half = 0.5 * MARGIN * float(np.hypot(table.size[0], table.size[1]))
    distance = half / math.tan(math.radians(FOV_DEG / 2))
    return CAMERA_FROM / np.linalg.norm(CAMERA_FROM) * distance


def frame_camera(vis: Any, table: Table) -> None:
    """The camera's orbit centre on the table's top, the camera at `camera_offset`."""
    target = np.array([table.center[0], table.center[1], table.top_z])
    centre = np.eye(4)
    centre[:3, 3] = target
    vis["/Cameras/default"].set_transform(centre)
    x, y, z = (float(v) for v in camera_offset(table))
    # the camera's own node is y-up (three.js): world (x, y, z) is (x, z, -y) there
    vis["/Cameras/default/rotated/<object>"].set_property("position", [x, z, -y])


def draw_legend(vis: Any, table: Table) -> None:
    """The legend's lines upright behind the table's far edge, facing the camera."""
    node = vis["legend"]
    node.delete()
    toward = camera_offset(table) * np.array([1.0, 1.0, 0.0])
    normal = toward / np.linalg.norm(toward)  # horizontal, towards the camera
    up = np.array([0.0, 0.0, 1.0])
    right = np.cross(up, normal)
    pose = np.eye(4)
    pose[:3, :3] = np.column_stack([right, up, normal])
    # from the table's centre away from the camera to its edge, the lines starting left of it
    across = float(np.abs(np.array(table.size[:2]) @ normal[:2])) / 2
    start = np.array(table.center) - across * normal - 0.2 * right
    pose[:3, 3] = start + np.array([0.0, 0.0, table.size[2] / 2 + 0.02])
    node.set_transform(pose)
    for k, (rgb, words) in enumerate(LEGEND):
        line = node[f"line{k}"]
        height = (len(LEGEND) - k) * LINE_M
        text = g.GenericTexture(
            {"type": "_text", "text": words, "font_size": 16, "font_face": "sans-serif"}
        )
        # the squares overlap: their empty pixels are discarded (alphaTest), not drawn
        # clear, or the nearest would hide the other lines' words
        words_on = g.MeshBasicMaterial(map=text, transparent=True, alphaTest=0.1)
        line["text"].set_object(Plane(TEXT_M, TEXT_M), words_on)
        line["text"].set_transform(_at(LINE_M + TEXT_M / 2, height))
        if rgb is not None:
            swatch = g.Box([0.6 * LINE_M, 0.6 * LINE_M, 0.01])
            line["swatch"].set_object(swatch, g.MeshLambertMaterial(color=rgb_hex(rgb)))
            line["swatch"].set_transform(_at(0.5 * LINE_M, height))


class Plane(g.Geometry):  # type: ignore[misc]
    """three.js's PlaneGeometry (width × height [m] in its x–y plane), which meshcat-python
    does not wrap."""

    def __init__(self, width: float, height: float) -> None:
        super().__init__()
        self.width, self.height = float(width), float(height)

    def lower(self, object_data: Any) -> dict[str, Any]:
        size = {"width": self.width, "height": self.height}
        return {"uuid": self.uuid, "type": "PlaneGeometry", **size}


def _at(x: float, y: float) -> np.ndarray:
    m = np.eye(4)
    m[:2, 3] = (x, y)
    return m
