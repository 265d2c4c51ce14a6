"""What the robot perceives after a run: the settled simulator state, never the planned one.

Both the observe-and-replan loop (`nlmanip.recovery`) and the look at an object in the hand
before it is set down (`nlmanip.set_down`) plan again from here.
"""

from __future__ import annotations

from nlmanip.scene import Scene
from nlmanip.stages.simulate import RobotState, SimulationOutcome


def observe(scene: Scene, outcome: SimulationOutcome) -> tuple[Scene, RobotState | None]:
    """The world as a run left it: every object at its settled pose and the robot as it ended
    — the arm where it stopped, the object in the hand if a grasp still holds it. An object
    held by no grasp the next plan could go on with goes back where it stood: it would float
    where the hand was and fall."""
    end = outcome.robot_end
    in_hand = end.in_hand if end is not None else None
    for oid, pose in outcome.final_poses.items():
        if oid == outcome.held and in_hand is None:
            continue
        scene = scene.with_pose(oid, pose)
    return scene, end
