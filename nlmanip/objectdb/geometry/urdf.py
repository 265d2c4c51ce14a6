"""URDF for the simulator: one rigid link, convex collision pieces, inertia from the solid.

pybullet collides a moving mesh as its convex hull, so collision is given as the object's convex
pieces (a mug's wall as trapezoidal prisms), which keeps containers hollow in simulation.
"""

from __future__ import annotations

from xml.sax.saxutils import quoteattr

from nlmanip.objectdb.geometry.mass import MassProperties


def urdf_text(
    name: str,
    visual_mesh: str,
    collision_meshes: list[str],
    mass: MassProperties,
    rgba: tuple[float, float, float, float],
    friction: float,
) -> str:
    cx, cy, cz = (float(v) for v in mass.com_object)
    i = mass.inertia_com
    collisions = "".join(
        f"    <collision><geometry><mesh filename={quoteattr(m)}/></geometry></collision>\n"
        for m in collision_meshes
    )
    r, g, b, a = rgba
    return (
        '<?xml version="1.0"?>\n'
        f"<robot name={quoteattr(name)}>\n"
        '  <link name="base">\n'
        "    <contact>"
        f'<lateral_friction value="{friction:.3f}"/><rolling_friction value="0.0001"/>'
        "</contact>\n"
        f'    <inertial><origin xyz="{cx:.6f} {cy:.6f} {cz:.6f}"/>'
        f'<mass value="{mass.mass_kg:.4f}"/>'
        f'<inertia ixx="{i[0, 0]:.3e}" ixy="{i[0, 1]:.3e}" ixz="{i[0, 2]:.3e}" '
        f'iyy="{i[1, 1]:.3e}" iyz="{i[1, 2]:.3e}" izz="{i[2, 2]:.3e}"/></inertial>\n'
        f"    <visual><geometry><mesh filename={quoteattr(visual_mesh)}/></geometry>"
        f'<material name="color"><color rgba="{r:.3f} {g:.3f} {b:.3f} {a:.3f}"/></material>'
        "</visual>\n"
        f"{collisions}"
        "  </link>\n"
        "</robot>\n"
    )
