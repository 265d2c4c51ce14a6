<?xml version="1.0"?>
<robot name="plate">
  <link name="base">
    <contact><lateral_friction value="1.000"/><rolling_friction value="0.0001"/></contact>
    <inertial><origin xyz="0.000000 -0.000000 0.006551"/><mass value="0.4500"/><inertia ixx="1.684e-03" ixy="7.549e-20" ixz="5.021e-21" iyy="1.684e-03" iyz="-3.838e-20" izz="3.348e-03"/></inertial>
    <visual><geometry><mesh filename="mesh.obj"/></geometry><material name="color"><color rgba="0.950 0.950 0.950 1.000"/></material></visual>
    <collision><geometry><mesh filename="collision/base_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_0.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_1.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_2.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_3.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_4.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_5.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_6.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_7.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_8.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_9.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_10.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_11.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_12.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_13.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_14.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_15.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_16.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_17.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_18.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_19.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_20.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_21.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_22.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_23.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_24.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_25.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_26.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_27.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_28.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_29.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_30.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_31.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_32.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_33.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_34.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_35.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_36.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_37.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_38.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_39.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_40.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_41.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_42.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_43.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_44.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_45.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_46.obj"/></geometry></collision>
    <collision><geometry><mesh filename="collision/rim_47.obj"/></geometry></collision>
  </link>
</robot>
