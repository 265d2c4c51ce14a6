<?xml version="1.0"?>
<robot name="tray">
  <link name="base">
    <contact><lateral_friction value="1.000"/><rolling_friction value="0.0001"/></contact>
    <inertial><origin xyz="0.000000 -0.000000 0.008586"/><mass value="0.5000"/><inertia ixx="3.585e-03" ixy="6.528e-20" ixz="-6.569e-20" iyy="6.479e-03" iyz="-6.702e-20" izz="9.999e-03"/></inertial>
    <visual><geometry><mesh filename="mesh.obj"/></geometry><material name="color"><color rgba="0.600 0.450 0.300 1.000"/></material></visual>
    <collision><geometry><mesh filename="collision/base_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_front_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_back_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_left_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_right_0.obj"/></geometry></collision>
  </link>
</robot>
