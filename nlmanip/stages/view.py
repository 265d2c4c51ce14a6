"""Stage `view`: what the 3-D views show, and the viewer component that shows it.

The simulator describes its robot as `Visual`s (primitives or meshes with world poses), the
core knows the scene, clouds, goals and grasps; a `Viewer` (the built-in one is meshcat,
`plugins/nlmanip_viewer_meshcat`) draws them under stable paths so a later stage replaces what
an earlier one drew. Colours follow the paper's Fig. 7: A blue, E purple, F grey.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from nlmanip.geometry import Pose
from nlmanip.objectdb.ply import LabelledCloud
from nlmanip.scene import Scene
from nlmanip.stages.grasp import Grasp
from nlmanip.stages.spatial import GoalPose

#: RGB of the A, E and F areas (Fig. 7 of the paper).
LABEL_RGB = {0: (0.62, 0.62, 0.62), 1: (0.15, 0.35, 0.95), 2: (0.6, 0.2, 0.75)}


@dataclass(frozen=True)
class Visual:
    """One drawable piece: `kind` box | sphere | cylinder | capsule | mesh, its size [m] (box:
    full extents; sphere: radius; cylinder/capsule: radius, length along its z), the mesh file
    for a mesh, its pose in the world and its colour."""

    name: str
    kind: str
    size_m: tuple[float, ...]
    pose: Pose
    rgba: tuple[float, float, float, float] = (0.8, 0.8, 0.8, 1.0)
    mesh: Path | None = None
    mesh_scale: tuple[float, float, float] = (1.0, 1.0, 1.0)


class Viewer(ABC):
    """A view-stage component: a 3-D view served at `url` (loopback only)."""

    name = "viewer"

    def __init__(self, context: object = None) -> None:
        self.context = context

    @property
    @abstractmethod
    def url(self) -> str:
        """Where a browser sees the view."""

    @abstractmethod
    def show_scene(self, scene: Scene, robot: Sequence[Visual] = ()) -> None:
        """The table, every object in its colour and the robot's pieces."""

    @abstractmethod
    def show_cloud(self, object_id: str, cloud: LabelledCloud, pose: Pose) -> None:
        """An object's labelled cloud (A blue, E purple, F grey) where the object stands."""

    @abstractmethod
    def show_goals(self, goals: Sequence[GoalPose]) -> None:
        """Sampled goal positions, coloured by their field weight."""

    @abstractmethod
    def show_grasp(self, grasp: Grasp, object_pose: Pose) -> None:
        """The grasp's contacts and the hand frame where the object stands."""

    @abstractmethod
    def static_html(self) -> str:
        """A self-contained page of what is shown now."""

    def close(self) -> None:  # noqa: B027 - a viewer may hold nothing to release
        """Stop serving."""
