"""A hand model as URDF, built from primitives: a palm box, capsule links, sphere fingertips.

Every link is convex (box, capsule, sphere), since pybullet collides moving meshes as their
convex hulls anyway. Coupled joints carry a `<mimic>` tag for other simulators; pybullet ignores
it, so the simulator's controller couples them (see `nlmanip.stages.hand`).
"""

from __future__ import annotations

import math

import numpy as np

from nlmanip.stages.hand import Finger, HandModel

_DENSITY = 1200.0  # kg/m³: plastic links with motors inside


def _capsule_rpy(direction: np.ndarray) -> tuple[float, float, float]:
    """rpy turning a link frame's z axis along `direction` (URDF capsules lie along z)."""
    d = direction / np.linalg.norm(direction)
    pitch = math.atan2(math.hypot(d[0], d[1]), d[2])
    yaw = math.atan2(d[1], d[0])
    return (0.0, pitch, yaw)


def _inertial(mass: float, radius: float, length: float) -> str:
    ixx = mass * (3 * radius**2 + length**2) / 12
    izz = mass * radius**2 / 2
    return (
        f'<inertial><mass value="{mass:.4f}"/>'
        f'<inertia ixx="{ixx:.3e}" iyy="{ixx:.3e}" izz="{izz:.3e}" '
        'ixy="0" ixz="0" iyz="0"/></inertial>'
    )


def _pad(f: Finger, offset: tuple[float, float, float]) -> str:
    """A flat pad as a box at the chain's end: thin along the closing direction."""
    axes = np.stack([np.asarray(f.closing_hand, float), *f.pad_axes], axis=1)
    r, p, y = _matrix_rpy(axes)
    a, b = f.pad_half_m
    x0, y0, z0 = offset
    origin = f'<origin xyz="{x0:.4f} {y0:.4f} {z0:.4f}" rpy="{r:.5f} {p:.5f} {y:.5f}"/>'
    size = f"{2 * f.tip_radius_m:.4f} {2 * a:.4f} {2 * b:.4f}"
    geometry = f'<geometry><box size="{size}"/></geometry>'
    return f"<visual>{origin}{geometry}</visual><collision>{origin}{geometry}</collision>"


def _stalk(f: Finger) -> str:
    """The rigid body carrying a finger whose base stands off the palm (a jaw's)."""
    height = f.base_position_m[2]
    radius = f.joints[0].link_radius_m
    origin = f'<origin xyz="0 0 {-height / 2:.4f}"/>'
    geometry = f'<geometry><box size="{2 * radius:.4f} {2 * radius:.4f} {height:.4f}"/></geometry>'
    return f"<visual>{origin}{geometry}</visual><collision>{origin}{geometry}</collision>"


def _matrix_rpy(m: np.ndarray) -> tuple[float, float, float]:
    pitch = math.atan2(-m[2, 0], math.hypot(m[0, 0], m[1, 0]))
    roll = math.atan2(m[2, 1], m[2, 2])
    yaw = math.atan2(m[1, 0], m[0, 0])
    return (roll, pitch, yaw)


def _link(
    name: str,
    offset: tuple[float, float, float],
    radius: float,
    tip: float | None,
    extra: str = "",
) -> str:
    length = float(np.linalg.norm(offset))
    shapes = [extra] if extra else []
    if length > 1e-6:
        mid = np.asarray(offset) / 2
        r, p, y = _capsule_rpy(np.asarray(offset, float))
        geometry = f'<geometry><capsule radius="{radius:.4f}" length="{length:.4f}"/></geometry>'
        origin = (
            f'<origin xyz="{mid[0]:.4f} {mid[1]:.4f} {mid[2]:.4f}" rpy="{r:.5f} {p:.5f} {y:.5f}"/>'
        )
        shapes.append(
            f"<visual>{origin}{geometry}</visual><collision>{origin}{geometry}</collision>"
        )
    if tip is not None:
        x, y, z = offset
        origin = f'<origin xyz="{x:.4f} {y:.4f} {z:.4f}"/>'
        geometry = f'<geometry><sphere radius="{tip:.4f}"/></geometry>'
        shapes.append(
            f"<visual>{origin}{geometry}</visual><collision>{origin}{geometry}</collision>"
        )
    mass = max(0.01, _DENSITY * math.pi * radius**2 * (length + 4 * radius / 3))
    return f'  <link name="{name}">{_inertial(mass, radius, length)}{"".join(shapes)}</link>\n'


def _finger(f: Finger, palm: str) -> str:
    out = []
    parent = palm
    x, y, z = f.base_position_m
    rr, pp, yy = f.base_rpy_rad
    origin = f'xyz="{x:.4f} {y:.4f} {z:.4f}" rpy="{rr:.5f} {pp:.5f} {yy:.5f}"'
    for k, j in enumerate(f.joints):
        child = f"{j.name}_link"
        last = k == len(f.joints) - 1
        extra = _pad(f, j.offset_m) if last and f.has_pad else ""
        if k == 0 and f.base_position_m[2] > 0 and j.kind == "prismatic":
            extra += _stalk(f)
        tip = f.tip_radius_m if last and not f.has_pad else None
        out.append(_link(child, j.offset_m, j.link_radius_m, tip, extra))
        ax = " ".join(f"{v:g}" for v in j.axis)
        mimic = f'<mimic joint="{j.coupled_to}" multiplier="{j.ratio:g}"/>' if j.coupled_to else ""
        out.append(
            f'  <joint name="{j.name}" type="{j.kind}"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin {origin}/><axis xyz="{ax}"/>'
            f'<limit lower="{j.lower:.4f}" upper="{j.upper:.4f}" '
            f'effort="{j.max_effort:g}" velocity="2.0"/>'
            f"{mimic}</joint>\n"
        )
        ox, oy, oz = j.offset_m
        origin = f'xyz="{ox:.4f} {oy:.4f} {oz:.4f}" rpy="0 0 0"'
        parent = child
    return "".join(out)


def hand_urdf(model: HandModel) -> str:
    sx, sy, sz = model.palm_size_m
    palm_geometry = f'<geometry><box size="{sx:.4f} {sy:.4f} {sz:.4f}"/></geometry>'
    palm_origin = f'<origin xyz="0 0 {-sz / 2:.4f}"/>'
    m = model.palm_mass_kg
    inertia = (
        f'<inertial><origin xyz="0 0 {-sz / 2:.4f}"/><mass value="{m:.3f}"/>'
        f'<inertia ixx="{m * (sy**2 + sz**2) / 12:.3e}" iyy="{m * (sx**2 + sz**2) / 12:.3e}" '
        f'izz="{m * (sx**2 + sy**2) / 12:.3e}" ixy="0" ixz="0" iyz="0"/></inertial>'
    )
    body = [
        '<?xml version="1.0"?>\n',
        f"<!-- {model.name}: generated from its hand model; {model.notes} -->\n",
        f'<robot name="{model.name}">\n',
        f'  <link name="palm">{inertia}<visual>{palm_origin}{palm_geometry}</visual>'
        f"<collision>{palm_origin}{palm_geometry}</collision></link>\n",
    ]
    for f in model.fingers:
        body.append(_finger(f, "palm"))
    body.append("</robot>\n")
    return "".join(body)
