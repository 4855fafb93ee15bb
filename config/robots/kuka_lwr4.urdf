<?xml version="1.0"?>
<!--
  A 7-DOF KUKA LWR 4-like arm, written for stiffrt from public facts only
  (KUKA LWR 4+ data sheet and the widely published DH description of the arm);
  it is NOT KUKA's model and the inertias are rough estimates.

  - Segment lengths: base to shoulder (A2 axis) 0.31 m (0.11 + 0.20),
    shoulder to elbow (A4) 0.40 m, elbow to wrist (A6) 0.39 m, wrist to
    flange 0.078 m. Axes: A1, A3, A5, A7 about the link's z axis; A2, A6
    about +y, A4 about -y (all zero at the upright stretched pose).
  - Masses: about 2 kg per segment (the arm weighs about 16 kg); the light
    last segment (A7 to flange) 0.3 kg, the flange itself 0.1 kg (merged
    into link 7 by the loader through the fixed joint). Centres of mass are
    placed plausibly along each segment, slightly off-axis; inertias are
    those of solid cylinders (radius 5-6 cm) of the segment length.
  - Torque limits (data sheet): 176, 176, 100, 100, 100, 38, 38 N·m.
  - Velocity limits (data sheet): 110, 110, 128, 128, 204, 184, 184 deg/s.
  - Position limits (data sheet): ±170° for A1, A3, A5, A7 and ±120° for
    A2, A4, A6.
  - Task: full 6-D pose at the flange (link lwr_flange, the unique leaf).
-->
<robot name="kuka_lwr4">
  <link name="lwr_base">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="lwr_link_1">
    <inertial>
      <origin xyz="0 -0.02 0.13" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.00846667" ixy="0" ixz="0" iyy="0.00846667" iyz="0" izz="0.0036"/>
    </inertial>
  </link>
  <link name="lwr_link_2">
    <inertial>
      <origin xyz="0 0.02 0.07" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.00846667" ixy="0" ixz="0" iyy="0.00846667" iyz="0" izz="0.0036"/>
    </inertial>
  </link>
  <link name="lwr_link_3">
    <inertial>
      <origin xyz="0 0.02 0.13" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.00846667" ixy="0" ixz="0" iyy="0.00846667" iyz="0" izz="0.0036"/>
    </inertial>
  </link>
  <link name="lwr_link_4">
    <inertial>
      <origin xyz="0 -0.02 0.07" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.00846667" ixy="0" ixz="0" iyy="0.00846667" iyz="0" izz="0.0036"/>
    </inertial>
  </link>
  <link name="lwr_link_5">
    <inertial>
      <origin xyz="0 0 0.12" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.00752917" ixy="0" ixz="0" iyy="0.00752917" iyz="0" izz="0.003025"/>
    </inertial>
  </link>
  <link name="lwr_link_6">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.00365" ixy="0" ixz="0" iyy="0.00365" iyz="0" izz="0.0025"/>
    </inertial>
  </link>
  <link name="lwr_link_7">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.00021" ixy="0" ixz="0" iyy="0.00021" iyz="0" izz="0.00024"/>
    </inertial>
  </link>
  <link name="lwr_flange">
    <inertial>
      <origin xyz="0 0 0.005" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="5e-5" ixy="0" ixz="0" iyy="5e-5" iyz="0" izz="8e-5"/>
    </inertial>
  </link>
  <joint name="lwr_a1_joint" type="revolute">
    <parent link="lwr_base"/>
    <child link="lwr_link_1"/>
    <origin xyz="0 0 0.11" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" effort="176" velocity="1.9199"/>
  </joint>
  <joint name="lwr_a2_joint" type="revolute">
    <parent link="lwr_link_1"/>
    <child link="lwr_link_2"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0944" upper="2.0944" effort="176" velocity="1.9199"/>
  </joint>
  <joint name="lwr_a3_joint" type="revolute">
    <parent link="lwr_link_2"/>
    <child link="lwr_link_3"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" effort="100" velocity="2.2340"/>
  </joint>
  <joint name="lwr_a4_joint" type="revolute">
    <parent link="lwr_link_3"/>
    <child link="lwr_link_4"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.0944" upper="2.0944" effort="100" velocity="2.2340"/>
  </joint>
  <joint name="lwr_a5_joint" type="revolute">
    <parent link="lwr_link_4"/>
    <child link="lwr_link_5"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" effort="100" velocity="3.5605"/>
  </joint>
  <joint name="lwr_a6_joint" type="revolute">
    <parent link="lwr_link_5"/>
    <child link="lwr_link_6"/>
    <origin xyz="0 0 0.19" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0944" upper="2.0944" effort="38" velocity="3.2114"/>
  </joint>
  <joint name="lwr_a7_joint" type="revolute">
    <parent link="lwr_link_6"/>
    <child link="lwr_link_7"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" effort="38" velocity="3.2114"/>
  </joint>
  <joint name="lwr_flange_joint" type="fixed">
    <parent link="lwr_link_7"/>
    <child link="lwr_flange"/>
    <origin xyz="0 0 0.078" rpy="0 0 0"/>
  </joint>
</robot>
