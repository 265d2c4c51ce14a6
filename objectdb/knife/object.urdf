<?xml version="1.0"?>
<robot name="knife">
  <link name="base">
    <contact><lateral_friction value="1.000"/><rolling_friction value="0.0001"/></contact>
    <inertial><origin xyz="-0.024129 0.000000 0.011769"/><mass value="0.1000"/><inertia ixx="6.931e-06" ixy="2.177e-21" ixz="1.541e-20" iyy="4.107e-04" iyz="-9.592e-23" izz="4.123e-04"/></inertial>
    <visual><geometry><mesh filename="mesh.obj"/></geometry><material name="color"><color rgba="0.750 0.750 0.800 1.000"/></material></visual>
    <collision><geometry><mesh filename="collision/handle_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/blade_0.obj"/></geometry></collision>
  </link>
</robot>
