"""`MeshcatViewer`: the 3-D views in a browser, through a loopback-only meshcat server.

The server runs as a child process (`nlmanip_viewer_meshcat.bridge`) started on first use and
stopped by `close()`; drawing goes over its ZMQ socket on 127.0.0.1. Paths are stable —
`scene/objects/<id>`, `scene/robot/<piece>`, `clouds/<id>`, `goals`, `field`, `grasp`,
`regions/<finger>` — so each stage's view replaces the last, and the trajectory's animation
moves the very nodes `show_scene` drew. A node's transform is always a rigid pose; a shape's
own offset (meshcat's cylinders stand along y, a mesh's scale) sits on its `shape` child.
"""

from __future__ import annotations

import contextlib
import io
import subprocess
import sys
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from nlmanip.errors import ResourceMissing
from nlmanip.geometry import Pose
from nlmanip.objectdb.ply import LabelledCloud
from nlmanip.scene import Scene
from nlmanip.stages.grasp import Grasp
from nlmanip.stages.spatial import GoalPose
from nlmanip.stages.view import (
    FINGER_RGB,
    LABEL_RGB,
    FieldPoints,
    FingerRegions,
    RobotAnimation,
    Viewer,
    Visual,
)

START_TIMEOUT_S = 20.0
#: A draw waits this long for the server's reply: meshcat's socket would wait forever for a
#: server that died, and the run drawing it with it.
REPLY_TIMEOUT_S = 30.0
#: What one run draws on the scene, cleared when the next draws the scene again.
RUN_LAYERS = ("clouds", "goals", "field", "grasp", "regions")
NAMED_COLOURS = {
    "red": 0xD62728, "blue": 0x1F77B4, "green": 0x2CA02C, "white": 0xEEEEEE,
    "orange": 0xFF7F0E, "brown": 0x8C564B, "black": 0x222222, "yellow": 0xE8C547,
}  # fmt: skip


class MeshcatViewer(Viewer):
    """meshcat 0.3.2 in the browser, served on 127.0.0.1 only."""

    name = "meshcat"

    def __init__(self, context: object = None, port: int | None = None) -> None:
        super().__init__(context)
        self.port = port
        self._server: subprocess.Popen[str] | None = None
        self._vis: Any = None
        self._url = ""
        self._closed = False

    # --- the server --------------------------------------------------------------------------

    @property
    def url(self) -> str:
        self._visualizer()
        return self._url

    def _visualizer(self) -> Any:
        if self._vis is not None:
            return self._vis
        if self._closed:
            raise ResourceMissing(
                "this viewer was closed; open a new one (`nlmanip view`, or /view in the app)"
            )
        import meshcat
        import zmq

        args = [sys.executable, "-m", "nlmanip_viewer_meshcat.bridge"]
        if self.port is not None:
            args.append(str(self.port))
        self._server = subprocess.Popen(
            args,
            stdin=subprocess.PIPE,  # the server ends when this pipe closes: see bridge.py
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            text=True,
        )
        assert self._server.stdout is not None
        deadline = time.monotonic() + START_TIMEOUT_S
        urls: dict[str, str] = {}
        while len(urls) < 2 and time.monotonic() < deadline:
            line = self._server.stdout.readline().strip()
            if not line:
                if self._server.poll() is not None:
                    break
                continue
            key, _, value = line.partition("=")
            urls[key] = value
        if len(urls) < 2:
            self.close()
            raise ResourceMissing(
                "the meshcat server did not start"
                + (f" (is port {self.port} free?)" if self.port else "")
            )
        self._url = urls["web_url"]
        # meshcat prints a "You can open the visualizer" banner: keep stdout for our output
        with contextlib.redirect_stdout(io.StringIO()):
            vis = meshcat.Visualizer(zmq_url=urls["zmq_url"])
        vis.window.zmq_socket.setsockopt(zmq.RCVTIMEO, int(REPLY_TIMEOUT_S * 1000))
        vis.window.zmq_socket.setsockopt(zmq.LINGER, 0)
        self._vis = vis
        return self._vis

    def close(self) -> None:
        self._closed = True
        if self._vis is not None:
            self._vis.window.zmq_socket.close()
        if self._server is not None:
            self._server.terminate()
            try:
                self._server.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self._server.kill()
            for pipe in (self._server.stdin, self._server.stdout):
                if pipe is not None:
                    pipe.close()
        self._server, self._vis = None, None

    # --- drawing -------------------------------------------------------------------------------

    def show_scene(self, scene: Scene, robot: Sequence[Visual] = ()) -> None:
        import meshcat.geometry as g

        from nlmanip_viewer_meshcat.framing import draw_legend, frame_camera

        vis = self._visualizer()
        # a new scene is a new picture: what a run drew on the last one would stand where
        # its objects used to be
        for layer in ("scene", *RUN_LAYERS):
            vis[layer].delete()
        t = scene.table
        table = vis["scene/table"]
        table.set_object(g.Box(list(t.size)), g.MeshLambertMaterial(color=0xC8A878))
        table.set_transform(_translation(t.center))
        for obj in scene:
            node = vis[f"scene/objects/{obj.id}"]
            colour = NAMED_COLOURS.get(obj.color or "", rgb_hex(obj.entry.rgba))
            if obj.entry.mesh_path is not None and obj.entry.mesh_path.is_file():
                node.set_object(
                    g.ObjMeshGeometry.from_file(str(obj.entry.mesh_path)),
                    g.MeshLambertMaterial(color=colour),
                )
            node.set_transform(obj.pose.matrix())
        for piece in robot:
            self._draw(vis[f"scene/robot/{piece.name}"], piece)
        draw_legend(vis, t)
        frame_camera(vis, t)

    def show_cloud(self, object_id: str, cloud: LabelledCloud, pose: Pose) -> None:
        import meshcat.geometry as g

        colours = np.array([LABEL_RGB[int(k)] for k in cloud.labels]).T
        node = self._visualizer()[f"clouds/{object_id}"]
        node.set_object(
            g.PointsGeometry(cloud.points_object.T.astype(np.float32), colours.astype(np.float32)),
            g.PointsMaterial(size=0.004),
        )
        node.set_transform(pose.matrix())

    def show_goals(self, goals: Sequence[GoalPose]) -> None:
        import meshcat.geometry as g

        node = self._visualizer()["goals"]
        node.delete()
        if not goals:
            return
        points = np.array([goal.pose.position for goal in goals]).T + np.array([[0], [0], [0.01]])
        weights = np.array([goal.weight for goal in goals])
        w = (weights - weights.min()) / max(float(np.ptp(weights)), 1e-9)
        colours = np.stack([w, 0.3 * np.ones_like(w), 1 - w])  # best red, worst blue
        node.set_object(
            g.PointsGeometry(points.astype(np.float32), colours.astype(np.float32)),
            g.PointsMaterial(size=0.012),
        )

    def show_grasp(self, grasp: Grasp, object_pose: Pose) -> None:
        import meshcat.geometry as g

        node = self._visualizer()["grasp"]
        node.delete()
        # drawn in the object's frame, so an animation carrying the object carries them too
        for c in grasp.contacts:
            label = {"F": 0, "A": 1, "E": 2}[c.label]
            colour = rgb_hex((*LABEL_RGB[label], 1.0))
            dot = node[f"contacts/{c.finger}"]
            dot.set_object(g.Sphere(0.006), g.MeshLambertMaterial(color=colour))
            dot.set_transform(_translation(c.position_object))
        node["hand"].set_object(g.triad(0.08))
        node["hand"].set_transform(grasp.hand_pose_object.matrix())
        node.set_transform(object_pose.matrix())

    def show_field(self, field: FieldPoints) -> None:
        import meshcat.geometry as g

        node = self._visualizer()["field"]
        node.delete()
        if len(field.weights) == 0:
            return
        w = np.clip(field.weights, 0.0, 1.0)
        # low weight pale yellow, the field's best deep red: a heat map over the table
        colours = np.stack([0.95 - 0.15 * w, 0.9 - 0.8 * w, 0.55 - 0.45 * w])
        node.set_object(
            g.PointsGeometry(field.points_world.T.astype(np.float32), colours.astype(np.float32)),
            g.PointsMaterial(size=0.008),
        )

    def show_regions(self, regions: Sequence[FingerRegions], object_pose: Pose) -> None:
        import meshcat.geometry as g

        node = self._visualizer()["regions"]
        node.delete()
        for k, region in enumerate(regions):
            rgb = np.array(FINGER_RGB[k % len(FINGER_RGB)])
            # the graspable region faded towards white, the ICR in the finger's full colour
            for part, points, colour, size in (
                ("graspable", region.graspable_object, 0.55 * rgb + 0.45, 0.004),
                ("icr", region.icr_object, rgb, 0.007),
            ):
                if len(points) == 0:
                    continue
                colours = np.repeat(colour[:, None], len(points), axis=1)
                node[f"{region.finger}/{part}"].set_object(
                    g.PointsGeometry(points.T.astype(np.float32), colours.astype(np.float32)),
                    g.PointsMaterial(size=size),
                )
        node.set_transform(object_pose.matrix())

    def show_trajectory(self, animation: RobotAnimation) -> None:
        from meshcat.animation import Animation

        vis = self._visualizer()
        clip = Animation(default_framerate=animation.fps)
        for frame in animation.frames:
            with clip.at_frame(vis, round(frame.time_s * animation.fps)) as at:
                for name, pose in frame.robot.items():
                    _key(at[f"scene/robot/{name}"], pose)
                for object_id, pose in frame.objects.items():
                    _key(at[f"scene/objects/{object_id}"], pose)
                    _key(at[f"clouds/{object_id}"], pose)
                for layer, object_id in animation.riders.items():
                    if object_id in frame.objects:
                        _key(at[layer], frame.objects[object_id])
        vis.set_animation(clip, play=True, repetitions=1)

    def static_html(self) -> str:
        html: str = self._visualizer().static_html()
        return html

    # --- pieces --------------------------------------------------------------------------------

    def _draw(self, node: Any, piece: Visual) -> None:
        import meshcat.geometry as g

        material = g.MeshLambertMaterial(
            color=rgb_hex(piece.rgba), opacity=piece.rgba[3], transparent=piece.rgba[3] < 1
        )
        offset = np.eye(4)
        if piece.kind == "box":
            geometry: Any = g.Box(list(piece.size_m))
        elif piece.kind == "sphere":
            geometry = g.Sphere(piece.size_m[0])
        elif piece.kind in ("cylinder", "capsule"):
            # meshcat's cylinders stand along y, URDF's along z
            geometry = g.Cylinder(piece.size_m[1], piece.size_m[0])
            offset[:3, :3] = [[1, 0, 0], [0, 0, -1], [0, 1, 0]]
        elif piece.kind == "mesh" and piece.mesh is not None:
            geometry = g.ObjMeshGeometry.from_file(str(piece.mesh))
            offset[:3, :3] = np.diag(piece.mesh_scale)
        else:
            return
        node["shape"].set_object(geometry, material)
        node["shape"].set_transform(offset)
        node.set_transform(piece.pose.matrix())


def _key(at: Any, pose: Pose) -> None:
    # the pose's own quaternion, in three.js's x, y, z, w order like pybullet's: meshcat's
    # set_transform would recover it from the matrix, a third of the time spent on a plan
    at.set_property("position", "vector3", [float(v) for v in pose.position])
    at.set_property("quaternion", "quaternion", [float(v) for v in pose.orientation])


def _translation(xyz: Any) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = np.asarray(xyz, float)
    return m


def rgb_hex(rgba: tuple[float, ...] | None) -> int:
    """A colour (RGB or RGBA, 0–1) as three.js's 0xRRGGBB; None is a neutral grey."""
    if rgba is None:
        return 0xB0B0B0
    r, gr, b = (max(0, min(255, round(255 * v))) for v in rgba[:3])
    return (r << 16) + (gr << 8) + b
