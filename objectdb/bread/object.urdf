<?xml version="1.0"?>
<robot name="bread">
  <link name="base">
    <contact><lateral_friction value="1.000"/><rolling_friction value="0.0001"/></contact>
    <inertial><origin xyz="-0.000000 0.000000 0.045356"/><mass value="0.3500"/><inertia ixx="5.057e-04" ixy="-2.262e-21" ixz="-1.108e-20" iyy="1.926e-03" iyz="-3.688e-21" izz="1.940e-03"/></inertial>
    <visual><geometry><mesh filename="mesh.obj"/></geometry><material name="color"><color rgba="0.800 0.600 0.300 1.000"/></material></visual>
    <collision><geometry><mesh filename="collision/loaf_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/crust_0.obj"/></geometry></collision>
  </link>
</robot>
