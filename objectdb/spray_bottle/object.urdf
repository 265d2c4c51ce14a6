<?xml version="1.0"?>
<robot name="spray_bottle">
  <link name="base">
    <contact><lateral_friction value="1.000"/><rolling_friction value="0.0001"/></contact>
    <inertial><origin xyz="0.002727 -0.000000 0.108352"/><mass value="0.3500"/><inertia ixx="1.657e-03" ixy="-2.169e-21" ixz="-1.030e-04" iyy="1.695e-03" iyz="-2.501e-20" izz="1.997e-04"/></inertial>
    <visual><geometry><mesh filename="mesh.obj"/></geometry><material name="color"><color rgba="0.200 0.550 0.850 1.000"/></material></visual>
    <collision><geometry><mesh filename="collision/body_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/shoulder_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/neck_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/head_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/nozzle_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/trigger_0.obj"/></geometry></collision>
  </link>
</robot>
