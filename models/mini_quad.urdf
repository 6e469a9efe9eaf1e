<?xml version="1.0"?>
<!-- mini_quad airframe (parameters and sources: docs/vehicle.md). Frames: base_link is FLU at the
     centre of mass. Rotor joints rotor_<i>_joint: origin = hub, axis z sign = spin direction
     (+1 counter-clockwise seen from above), limit velocity = max speed [rad/s]. -->
<robot name="mini_quad">
  <material name="body"><color rgba="0.15 0.15 0.17 1"/></material>
  <material name="ccw"><color rgba="0.1 0.5 0.9 0.6"/></material>
  <material name="cw"><color rgba="0.9 0.4 0.1 0.6"/></material>
  <material name="camera"><color rgba="0.3 0.3 0.3 1"/></material>
  <link name="base_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.142"/><inertia ixx="9.27e-05" ixy="0" ixz="0" iyy="9.27e-05" iyz="0" izz="0.0001586"/></inertial>
    <visual><geometry><box size="0.06 0.03 0.02"/></geometry><material name="body"/></visual>
    <visual><origin rpy="0 0 0.785398"/><geometry><box size="0.1160 0.0100 0.0100"/></geometry><material name="body"/></visual>
    <visual><origin rpy="0 0 2.356194"/><geometry><box size="0.1160 0.0100 0.0100"/></geometry><material name="body"/></visual>
    <collision><geometry><sphere radius="0.116"/></geometry></collision>
  </link>
  <link name="rotor_0">
    <visual><geometry><cylinder radius="0.033" length="0.004"/></geometry><material name="ccw"/></visual>
  </link>
  <joint name="rotor_0_joint" type="continuous"><parent link="base_link"/><child link="rotor_0"/><origin xyz="0.04101 -0.04101 0.0150"/><axis xyz="0 0 1"/><limit velocity="7100" effort="1"/></joint>
  <link name="rotor_1">
    <visual><geometry><cylinder radius="0.033" length="0.004"/></geometry><material name="ccw"/></visual>
  </link>
  <joint name="rotor_1_joint" type="continuous"><parent link="base_link"/><child link="rotor_1"/><origin xyz="-0.04101 0.04101 0.0150"/><axis xyz="0 0 1"/><limit velocity="7100" effort="1"/></joint>
  <link name="rotor_2">
    <visual><geometry><cylinder radius="0.033" length="0.004"/></geometry><material name="cw"/></visual>
  </link>
  <joint name="rotor_2_joint" type="continuous"><parent link="base_link"/><child link="rotor_2"/><origin xyz="0.04101 0.04101 0.0150"/><axis xyz="0 0 -1"/><limit velocity="7100" effort="1"/></joint>
  <link name="rotor_3">
    <visual><geometry><cylinder radius="0.033" length="0.004"/></geometry><material name="cw"/></visual>
  </link>
  <joint name="rotor_3_joint" type="continuous"><parent link="base_link"/><child link="rotor_3"/><origin xyz="-0.04101 -0.04101 0.0150"/><axis xyz="0 0 -1"/><limit velocity="7100" effort="1"/></joint>
  <link name="camera_front"><visual><geometry><box size="0.025 0.09 0.025"/></geometry><material name="camera"/></visual></link>
  <joint name="camera_front_joint" type="fixed"><parent link="base_link"/><child link="camera_front"/><origin xyz="0.04 0 0.0" rpy="0 0 0.000000"/></joint>
  <link name="front_optical"/>
  <joint name="front_optical_joint" type="fixed"><parent link="camera_front"/><child link="front_optical"/><origin rpy="-1.570796 0 -1.570796"/></joint>
  <agri_fly_airframe linear_drag="0.024" angular_drag="0.0" collision_radius="0.116" landing_gear_height="0.02"/>
  <agri_fly_rotor joint="rotor_0_joint" thrust_coefficient="4.32e-08" torque_coefficient="3.490560e-10" min_speed="300" time_constant_up="0.0" time_constant_down="0.0" rotor_inertia="0.0"/>
  <agri_fly_rotor joint="rotor_1_joint" thrust_coefficient="4.32e-08" torque_coefficient="3.490560e-10" min_speed="300" time_constant_up="0.0" time_constant_down="0.0" rotor_inertia="0.0"/>
  <agri_fly_rotor joint="rotor_2_joint" thrust_coefficient="4.32e-08" torque_coefficient="3.490560e-10" min_speed="300" time_constant_up="0.0" time_constant_down="0.0" rotor_inertia="0.0"/>
  <agri_fly_rotor joint="rotor_3_joint" thrust_coefficient="4.32e-08" torque_coefficient="3.490560e-10" min_speed="300" time_constant_up="0.0" time_constant_down="0.0" rotor_inertia="0.0"/>
</robot>
