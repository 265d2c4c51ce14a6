<?xml version="1.0"?>
<robot name="spoon">
  <link name="base">
    <contact><lateral_friction value="1.000"/><rolling_friction value="0.0001"/></contact>
    <inertial><origin xyz="0.007539 -0.000000 0.006770"/><mass value="0.0400"/><inertia ixx="2.838e-06" ixy="-6.416e-22" ixz="-1.367e-06" iyy="9.101e-05" iyz="-9.188e-23" izz="9.329e-05"/></inertial>
    <visual><geometry><mesh filename="mesh.obj"/></geometry><material name="color"><color rgba="0.800 0.800 0.820 1.000"/></material></visual>
    <collision><geometry><mesh filename="collision/handle_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/bowl_0.obj"/></geometry></collision>
  </link>
</robot>
