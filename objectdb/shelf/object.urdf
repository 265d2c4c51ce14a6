<?xml version="1.0"?>
<robot name="shelf">
  <link name="base">
    <contact><lateral_friction value="1.000"/><rolling_friction value="0.0001"/></contact>
    <inertial><origin xyz="0.000000 -0.000000 0.175753"/><mass value="2.0000"/><inertia ixx="5.895e-02" ixy="-4.109e-19" ixz="9.428e-19" iyy="1.508e-02" iyz="-1.224e-17" izz="5.240e-02"/></inertial>
    <visual><geometry><mesh filename="mesh.obj"/></geometry><material name="color"><color rgba="0.750 0.600 0.400 1.000"/></material></visual>
    <collision><geometry><mesh filename="collision/board_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/panel_left_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/panel_right_0.obj"/></geometry></collision>
  </link>
</robot>
