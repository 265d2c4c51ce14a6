"""Stage `view`: what the 3-D views show, and the viewer component that shows it.

The simulator describes its robot as `Visual`s (primitives or meshes with world poses), the
core knows the scene, clouds, goals and grasps; a `Viewer` (the built-in one is meshcat,
`plugins/nlmanip_viewer_meshcat`) draws them under stable paths so a later stage replaces what
an earlier one drew. Colours follow the paper's Fig. 7: A blue, E purple, F grey.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from nlmanip.geometry import Pose
from nlmanip.objectdb.ply import LabelledCloud
from nlmanip.scene import Scene
from nlmanip.stages.grasp import Grasp
from nlmanip.stages.spatial import GoalPose

#: RGB of the A, E and F areas (Fig. 7 of the paper).
LABEL_RGB = {0: (0.62, 0.62, 0.62), 1: (0.15, 0.35, 0.95), 2: (0.6, 0.2, 0.75)}
#: RGB of each finger's regions, in the hand's finger order (cycled for larger hands).
FINGER_RGB = (
    (0.95, 0.45, 0.1), (0.1, 0.7, 0.3), (0.9, 0.8, 0.1), (0.1, 0.75, 0.85), (0.85, 0.2, 0.45),
)  # fmt: skip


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


@dataclass(frozen=True)
class FieldPoints:
    """A semantic field as the views show it: world points (N, 3) [m] around the reference and
    the field's weight at each (N,), 1 at its best point."""

    relation: str
    reference_id: str
    points_world: NDArray[np.float64] = field(repr=False)
    weights: NDArray[np.float64] = field(repr=False)


@dataclass(frozen=True)
class FingerRegions:
    """One finger's areas on the object, as cloud points (object frame): where it may touch
    for the task (G1/G2) and its independent contact region (ICR) around the chosen contact."""

    finger: str
    graspable_object: NDArray[np.float64] = field(repr=False)
    icr_object: NDArray[np.float64] = field(repr=False)


@dataclass(frozen=True)
class Frame:
    """One instant of a plan: each robot piece's world pose, by the `Visual.name` `show_scene`
    drew it under, and the world pose of every object that moves (the one held)."""

    time_s: float
    robot: Mapping[str, Pose]
    objects: Mapping[str, Pose]


@dataclass(frozen=True)
class RobotAnimation:
    """A plan as evenly spaced frames, `fps` of them per second of plan time; `riders` the
    layers drawn on an object that move with it (layer → object id: the grasp's contacts and
    regions ride on the grasped object, else they stay where it stood)."""

    frames: tuple[Frame, ...]
    fps: float
    riders: Mapping[str, str] = field(default_factory=dict)

    @property
    def duration_s(self) -> float:
        return self.frames[-1].time_s if self.frames else 0.0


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
        """The table, every object in its colour and the robot's pieces — a new picture:
        what earlier runs drew on the last scene (clouds, goals, field, grasp, regions) goes."""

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
    def show_field(self, field: FieldPoints) -> None:
        """A semantic field as points around its reference, coloured by weight."""

    @abstractmethod
    def show_regions(self, regions: Sequence[FingerRegions], object_pose: Pose) -> None:
        """Each finger's graspable region and ICR, in the finger's colour, where the object
        stands."""

    @abstractmethod
    def show_trajectory(self, animation: RobotAnimation) -> None:
        """The plan as an animation of the robot pieces and the held object that
        `show_scene` drew."""

    @abstractmethod
    def static_html(self) -> str:
        """A self-contained page of what is shown now."""

    def close(self) -> None:  # noqa: B027 - a viewer may hold nothing to release
        """Stop serving."""
