"""A motion plan as an animation: the robot's pieces per frame from the world's forward
kinematics, and the held object moving rigidly with the hand between grasp and release.

Frames follow the phases as the simulator runs them: each phase's arm trajectory first, then
its hand command — fingers close onto the grasp after a `close` phase and open after a
`release` one, over `HAND_S`. While held, object_world = hand_world(q) ∘ grasp.hand_pose_objectⁱⁿᵛ.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from nlmanip.geometry import Pose
from nlmanip.stages.grasp import Grasp
from nlmanip.stages.motion import MotionPlan, MotionStep
from nlmanip.stages.simulate import HandQ, RobotWorld
from nlmanip.stages.view import Frame, RobotAnimation

Array = NDArray[np.float64]
#: Frames per second of plan time: smooth in the browser, light over the socket.
DEFAULT_FPS = 25.0
#: How long the fingers take to close or open in the animation [s].
HAND_S = 0.4


def animate(
    world: RobotWorld,
    plan: MotionPlan,
    open_hand: HandQ,
    fps: float = DEFAULT_FPS,
) -> RobotAnimation:
    """`plan` played in `world` (used for its kinematics only, its robot moved by it), the
    hand starting at `open_hand`."""
    builder = _Builder(world, dict(open_hand), fps)
    for step in plan.steps:
        builder.step(step)
    return RobotAnimation(tuple(builder.frames), fps)


class _Builder:
    def __init__(self, world: RobotWorld, hand_q: dict[str, tuple[float, ...]], fps: float) -> None:
        self.world, self.hand_q, self.fps = world, hand_q, fps
        self.open_q = dict(hand_q)
        self.frames: list[Frame] = []
        self.held: tuple[str, Grasp] | None = None
        self.q: Array | None = None
        self.gripped = False  # the hand has closed or opened in this plan

    def step(self, step: MotionStep) -> None:
        grasp, object_id = step.grasp, step.object_id
        if not self.gripped and step.hand == "hold" and grasp and object_id:
            # a plan that starts with the object already in the hand (a follow-up instruction)
            self.held = (object_id, grasp)
        if step.hand == "open":
            self.hand_q = dict(step.hand_q or self.open_q)
        traj = step.trajectory
        if len(traj.times_s):
            start = self.frames[-1].time_s if self.frames else 0.0
            count = max(1, int(np.ceil(traj.duration_s * self.fps)))
            for k in range(0 if not self.frames else 1, count + 1):
                # frame times stay multiples of 1/fps: a viewer numbers frames by them
                t = min(k / self.fps, traj.duration_s)
                q = np.array(
                    [np.interp(t, traj.times_s, traj.waypoints_rad[:, j])
                     for j in range(traj.waypoints_rad.shape[1])]
                )  # fmt: skip
                self._frame(start + k / self.fps, q)
        if step.hand == "close" and grasp and object_id:
            self._move_fingers(dict(step.hand_q or grasp.joints))
            self.held, self.gripped = (object_id, grasp), True
        elif step.hand == "release":
            self.held, self.gripped = None, True
            self._move_fingers(dict(step.hand_q or self.open_q))

    def _move_fingers(self, target: dict[str, tuple[float, ...]]) -> None:
        if self.q is None:
            self.hand_q = {**self.hand_q, **target}
            return
        start = dict(self.hand_q)
        t0 = self.frames[-1].time_s
        count = max(1, int(np.ceil(HAND_S * self.fps)))
        for k in range(1, count + 1):
            a = k / count
            self.hand_q = {
                f: tuple((1 - a) * np.asarray(start.get(f, q)) + a * np.asarray(q))
                for f, q in {**start, **target}.items()
            }
            self._frame(t0 + k / self.fps, self.q)

    def _frame(self, time_s: float, q: Array) -> None:
        self.q = q
        robot = {v.name: v.pose for v in self.world.robot_visuals(q, self.hand_q)}
        objects: dict[str, Pose] = {}
        if self.held is not None:
            object_id, grasp = self.held
            pose = self.world.hand_pose(q).compose(grasp.hand_pose_object.inverse())
            objects[object_id] = pose
        self.frames.append(Frame(time_s, robot, objects))
