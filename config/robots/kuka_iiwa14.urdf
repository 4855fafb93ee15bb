<?xml version="1.0"?>
<!--
  KUKA LBR iiwa 14 R820 (7 joints) with a Robotiq 2F-85 gripper, written for
  stiffrt from published figures; it is not KUKA's file.

  Sources:
  - Lengths 0.36 / 0.42 / 0.40 / 0.126 m (base to A2, A2 to A4, A4 to A6,
    A6 to flange), axis ranges +-170, 120, 170, 120, 170, 120, 175 deg,
    maximum torques 320, 320, 176, 176, 110, 40, 40 N·m and speeds 85, 85,
    100, 75, 130, 135, 135 deg/s: KUKA "LBR iiwa" brochure / LBR iiwa 14
    R820 data sheet (axis data table).
  - Points on the joint axes, link masses (6.404, 7.89, 2.54, 4.82, 1.76,
    2.5, 0.42 kg), centres of mass and principal moments of inertia, all at
    q = 0 in the base frame with the principal axes along the base axes:
    Explicit-robotics documentation, "Kuka LBR iiwa14" (M. C. Nah, J. Lachner
    et al., MIT Newman lab). All link frames here are parallel to the base
    at q = 0, so the tensors are diagonal in them; joint 4 turns about -y.
    One correction: the published principal moments of link 3, (0.02,
    0.02, 0.06) kg·m², violate the triangle inequality (no rigid body has
    them; stiffrt's loader refuses them). Its third moment is set to 0.04,
    the largest the other two allow (a thin plate).
  - Robotiq 2F-85: 0.925 kg, 85 mm stroke, 20-235 N grip force, 20-150 mm/s
    (Robotiq 2F-85 datasheet); its COM/inertia, finger masses and the TCP
    0.15 m past the coupling are estimates, the linkage fingers are modelled
    as straight prismatic joints (the right one a <mimic>).
  - Frames with zero mass: iiwa_flange and iiwa_tcp. Chain: iiwa_link_0 to
    iiwa_tcp (the gripper body is lumped into link 7, the fingers ignored).
-->
<robot name="kuka_iiwa14">
  <!-- base: its inertia never enters the arm dynamics -->
  <link name="iiwa_link_0"/>
  <link name="iiwa_link_1">
    <inertial>
      <origin xyz="0 -0.014 0.102" rpy="0 0 0"/>
      <mass value="6.404"/>
      <inertia ixx="0.069" ixy="0" ixz="0" iyy="0.071" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <link name="iiwa_link_2">
    <inertial>
      <origin xyz="0 0.016 0.064" rpy="0 0 0"/>
      <mass value="7.89"/>
      <inertia ixx="0.08" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="iiwa_link_3">
    <inertial>
      <origin xyz="0 0.019 0.098" rpy="0 0 0"/>
      <mass value="2.54"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.04"/>
    </inertial>
  </link>
  <link name="iiwa_link_4">
    <inertial>
      <origin xyz="0 -0.02 0.086" rpy="0 0 0"/>
      <mass value="4.82"/>
      <inertia ixx="0.04" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="iiwa_link_5">
    <inertial>
      <origin xyz="0 -0.013 0.066" rpy="0 0 0"/>
      <mass value="1.76"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="iiwa_link_6">
    <inertial>
      <origin xyz="0 0.06 0.016" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.007" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.005"/>
    </inertial>
  </link>
  <link name="iiwa_link_7">
    <inertial>
      <origin xyz="0 0 0.011" rpy="0 0 0"/>
      <mass value="0.42"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0005"/>
    </inertial>
  </link>
  <joint name="iiwa_joint_1" type="revolute">
    <parent link="iiwa_link_0"/><child link="iiwa_link_1"/>
    <origin xyz="0 0 0.1525" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705972839" upper="2.96705972839" effort="320" velocity="1.483529864195"/>
  </joint>
  <joint name="iiwa_joint_2" type="revolute">
    <parent link="iiwa_link_1"/><child link="iiwa_link_2"/>
    <origin xyz="0 -0.013 0.2075" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395102393" upper="2.094395102393" effort="320" velocity="1.483529864195"/>
  </joint>
  <joint name="iiwa_joint_3" type="revolute">
    <parent link="iiwa_link_2"/><child link="iiwa_link_3"/>
    <origin xyz="0 0.013 0.2325" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705972839" upper="2.96705972839" effort="176" velocity="1.745329251994"/>
  </joint>
  <joint name="iiwa_joint_4" type="revolute">
    <parent link="iiwa_link_3"/><child link="iiwa_link_4"/>
    <origin xyz="0 0.011 0.1875" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.094395102393" upper="2.094395102393" effort="176" velocity="1.308996938996"/>
  </joint>
  <joint name="iiwa_joint_5" type="revolute">
    <parent link="iiwa_link_4"/><child link="iiwa_link_5"/>
    <origin xyz="0 -0.011 0.2125" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705972839" upper="2.96705972839" effort="110" velocity="2.268928027593"/>
  </joint>
  <joint name="iiwa_joint_6" type="revolute">
    <parent link="iiwa_link_5"/><child link="iiwa_link_6"/>
    <origin xyz="0 -0.062 0.1875" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395102393" upper="2.094395102393" effort="40" velocity="2.356194490192"/>
  </joint>
  <joint name="iiwa_joint_7" type="revolute">
    <parent link="iiwa_link_6"/><child link="iiwa_link_7"/>
    <origin xyz="0 0.062 0.0796" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05432619099" upper="3.05432619099" effort="40" velocity="2.356194490192"/>
  </joint>
  <!-- flange frame, 1.306 m above the base at q = 0 (zero mass) -->
  <link name="iiwa_flange">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="iiwa_flange_joint" type="fixed">
    <parent link="iiwa_link_7"/><child link="iiwa_flange"/>
    <origin xyz="0 0 0.0464" rpy="0 0 0"/>
  </joint>
  <!-- Robotiq 2F-85: 0.925 kg (datasheet); COM and inertia: a 40 mm x 130 mm cylinder (estimate) -->
  <link name="iiwa_gripper">
    <inertial>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <mass value="0.925"/>
      <inertia ixx="0.001672708333" ixy="0" ixz="0" iyy="0.001672708333" iyz="0" izz="0.00074"/>
    </inertial>
  </link>
  <joint name="iiwa_gripper_mount" type="fixed">
    <parent link="iiwa_flange"/><child link="iiwa_gripper"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="iiwa_left_finger">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="8.333333e-06" ixy="0" ixz="0" iyy="8.333333e-06" iyz="0" izz="3.333333e-06"/>
    </inertial>
  </link>
  <link name="iiwa_right_finger">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="8.333333e-06" ixy="0" ixz="0" iyy="8.333333e-06" iyz="0" izz="3.333333e-06"/>
    </inertial>
  </link>
  <joint name="iiwa_left_finger_joint" type="prismatic">
    <parent link="iiwa_gripper"/><child link="iiwa_left_finger"/>
    <origin xyz="0 0 0.13" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.0425" effort="235" velocity="0.15"/>
  </joint>
  <joint name="iiwa_right_finger_joint" type="prismatic">
    <parent link="iiwa_gripper"/><child link="iiwa_right_finger"/>
    <origin xyz="0 0 0.13" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.0425" effort="235" velocity="0.15"/>
    <mimic joint="iiwa_left_finger_joint" multiplier="1" offset="0"/>
  </joint>
  <!-- TCP between the fingertips, 0.15 m from the coupling (zero mass) -->
  <link name="iiwa_tcp">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="iiwa_tcp_joint" type="fixed">
    <parent link="iiwa_gripper"/><child link="iiwa_tcp"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
</robot>
