<?xml version="1.0"?>
<robot name="screwdriver">
  <link name="base">
    <contact><lateral_friction value="1.000"/><rolling_friction value="0.0001"/></contact>
    <inertial><origin xyz="-0.046254 0.000000 0.012990"/><mass value="0.0800"/><inertia ixx="7.216e-06" ixy="-3.182e-22" ixz="8.698e-21" iyy="9.708e-05" iyz="-9.760e-24" izz="9.708e-05"/></inertial>
    <visual><geometry><mesh filename="mesh.obj"/></geometry><material name="color"><color rgba="0.850 0.150 0.150 1.000"/></material></visual>
    <collision><geometry><mesh filename="collision/handle_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/shaft_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/tip_0.obj"/></geometry></collision>
  </link>
</robot>
