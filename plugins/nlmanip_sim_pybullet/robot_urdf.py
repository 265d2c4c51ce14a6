"""The robot as one URDF: pybullet_data's Panda arm, a wrist bracket, and a hand on the flange.

The Panda's own gripper is cut off (links after `panda_link8`), its meshes are referenced by
absolute path, and the hand's URDF (generated from its model) is grafted onto the flange
through an 8 cm bracket, as the real DLR hand sits on its arm: without it the palm's edge
hits the forearm in side grasps. The composed file is written once into the cache, keyed by
a hash of its text.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

from nlmanip.atomic import write_atomic
from nlmanip.stages.hand import HandModel
from nlmanip.stages.hand_urdf import hand_urdf

ARM_JOINTS = tuple(f"panda_joint{i}" for i in range(1, 8))
#: Flange to the bracket's far end [m].
BRACKET_M = 0.08
PALM_LINK = "palm"
#: A ready pose: elbow up, the hand pointing down in front of the robot.
READY_Q = (0.0, -0.55, 0.0, -2.2, 0.0, 1.65, 0.785)


def panda_source() -> tuple[str, Path]:
    import pybullet_data

    folder = Path(pybullet_data.getDataPath()) / "franka_panda"
    return (folder / "panda.urdf").read_text(), folder


def arm_only(text: str, folder: Path) -> str:
    """The Panda's links and joints up to the flange (`panda_link8`), meshes made absolute."""
    body = text[text.index("<robot") : text.rindex("</robot>")]
    body = body[body.index(">") + 1 :]
    cut = body.index('<joint name="panda_hand_joint"')
    arm = body[:cut]
    return arm.replace("package://meshes/", f"{folder / 'meshes'}/")


def graft(hand: HandModel) -> str:
    """The hand's links and joints, its palm fixed to the bracket on the flange."""
    text = hand_urdf(hand)
    inner = text[text.index("<robot") :]
    inner = inner[inner.index(">") + 1 : inner.rindex("</robot>")]
    offset = BRACKET_M + hand.flange_offset_m
    bracket = (
        '  <link name="bracket"><inertial><origin xyz="0 0 0.04"/><mass value="0.3"/>'
        '<inertia ixx="2e-4" iyy="2e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial>'
        f'<visual><origin xyz="0 0 {BRACKET_M / 2:.4f}"/><geometry><cylinder radius="0.035" '
        f'length="{BRACKET_M:.4f}"/></geometry></visual>'
        f'<collision><origin xyz="0 0 {BRACKET_M / 2:.4f}"/><geometry><cylinder radius="0.035" '
        f'length="{BRACKET_M:.4f}"/></geometry></collision></link>\n'
        '  <joint name="bracket_joint" type="fixed"><parent link="panda_link8"/>'
        '<child link="bracket"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>\n'
        '  <joint name="palm_joint" type="fixed"><parent link="bracket"/>'
        f'<child link="{PALM_LINK}"/><origin xyz="0 0 {offset:.4f}" rpy="0 0 0"/>'
        "</joint>\n"
    )
    return bracket + inner


def robot_urdf(hand: HandModel) -> str:
    text, folder = panda_source()
    name = re.sub(r"[^a-z0-9_]", "_", hand.name.lower())
    return (
        '<?xml version="1.0"?>\n'
        f"<!-- pybullet_data's Panda arm with the {hand.name} hand; composed by nlmanip -->\n"
        f'<robot name="panda_{name}">\n{arm_only(text, folder)}{graft(hand)}</robot>\n'
    )


def robot_model_hash(hand: HandModel) -> str:
    """A hash of the robot model that is the same on every machine (mesh paths left out)."""
    text, _ = panda_source()
    return hashlib.sha256((text + hand_urdf(hand) + f"{BRACKET_M}").encode()).hexdigest()[:16]


def write_robot_urdf(hand: HandModel, cache: Path) -> Path:
    """The composed URDF's path in `cache` (written once per distinct text)."""
    text = robot_urdf(hand)
    digest = hashlib.sha256(text.encode()).hexdigest()[:16]
    path = cache / "robots" / f"panda_{hand.name}_{digest}.urdf"
    if not path.exists():
        path.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(path, text)
    return path
