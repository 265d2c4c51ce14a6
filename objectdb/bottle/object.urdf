<?xml version="1.0"?>
<robot name="bottle">
  <link name="base">
    <contact><lateral_friction value="1.000"/><rolling_friction value="0.0001"/></contact>
    <inertial><origin xyz="-0.000000 -0.000000 0.103174"/><mass value="0.4500"/><inertia ixx="1.850e-03" ixy="-8.440e-22" ixz="-4.970e-20" iyy="1.850e-03" iyz="-6.230e-20" izz="2.254e-04"/></inertial>
    <visual><geometry><mesh filename="mesh.obj"/></geometry><material name="color"><color rgba="0.300 0.700 0.400 1.000"/></material></visual>
    <collision><geometry><mesh filename="collision/body_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/shoulder_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/neck_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/mouth_0.obj"/></geometry></collision>
  </link>
</robot>
