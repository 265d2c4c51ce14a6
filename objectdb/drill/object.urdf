<?xml version="1.0"?>
<robot name="drill">
  <link name="base">
    <contact><lateral_friction value="1.000"/><rolling_friction value="0.0001"/></contact>
    <inertial><origin xyz="-0.003950 -0.000000 0.128330"/><mass value="0.8000"/><inertia ixx="4.772e-03" ixy="4.925e-20" ixz="-6.056e-04" iyy="5.863e-03" iyz="-3.492e-20" izz="1.499e-03"/></inertial>
    <visual><geometry><mesh filename="mesh.obj"/></geometry><material name="color"><color rgba="0.900 0.450 0.100 1.000"/></material></visual>
    <collision><geometry><mesh filename="collision/housing_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/chuck_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/bit_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/grip_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/trigger_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/battery_0.obj"/></geometry></collision>
  </link>
</robot>
