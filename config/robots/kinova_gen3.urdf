<?xml version="1.0"?>
<!--
  Kinova Gen3 7-DOF (spherical wrist) with a Robotiq 2F-85 gripper, written
  for stiffrt from published figures; it is not Kinova's file.

  Sources:
  - Joint frames, masses, centres of mass and inertia tensors of the
    actuator links, joint ranges (joint 2 +-2.41, 4 +-2.66, 6 +-2.23 rad;
    joints 1, 3, 5 and 7 turn without limit: continuous), torque limits
    (39 N·m for the large actuators 1-4, 9 N·m for the small actuators 5-7)
    and joint speed (0.8727 rad/s): Kinova "Gen3 Ultra lightweight robot
    User Guide" (inertial parameter and DH tables) and the URDF figures
    Kinova publishes with it (GEN3_URDF_V12, no vision module). The 180 deg
    rotations are written as exact pi.
  - Robotiq 2F-85 (the gripper Kinova ships with the Gen3): 0.925 kg, 85 mm
    stroke (Robotiq datasheet); its COM/inertia, finger masses and the TCP
    0.15 m past the coupling are estimates, the fingers are straight
    prismatic joints (the right one a <mimic>).
  - Frames with zero mass: end_effector_link (tool flange) and gen3_tcp.
    Chain: base_link to gen3_tcp.
-->
<robot name="kinova_gen3">
  <!-- base: its inertia never enters the arm dynamics -->
  <link name="base_link"/>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="-2.3e-05 -0.010364 -0.07336" rpy="0 0 0"/>
      <mass value="1.3773"/>
      <inertia ixx="0.00457" ixy="1e-06" ixz="2e-06" iyy="0.004831" iyz="0.000448" izz="0.001409"/>
    </inertial>
  </link>
  <link name="half_arm_1_link">
    <inertial>
      <origin xyz="-4.4e-05 -0.09958 -0.013278" rpy="0 0 0"/>
      <mass value="1.1636"/>
      <inertia ixx="0.011088" ixy="5e-06" ixz="0" iyy="0.001072" iyz="-0.000691" izz="0.011255"/>
    </inertial>
  </link>
  <link name="half_arm_2_link">
    <inertial>
      <origin xyz="-4.4e-05 -0.006641 -0.117892" rpy="0 0 0"/>
      <mass value="1.1636"/>
      <inertia ixx="0.010932" ixy="0" ixz="-7e-06" iyy="0.011127" iyz="0.000606" izz="0.001043"/>
    </inertial>
  </link>
  <link name="forearm_link">
    <inertial>
      <origin xyz="-1.8e-05 -0.075478 -0.015006" rpy="0 0 0"/>
      <mass value="0.9302"/>
      <inertia ixx="0.008147" ixy="-1e-06" ixz="0" iyy="0.000631" iyz="-0.0005" izz="0.008316"/>
    </inertial>
  </link>
  <link name="spherical_wrist_1_link">
    <inertial>
      <origin xyz="1e-06 -0.009432 -0.063883" rpy="0 0 0"/>
      <mass value="0.6781"/>
      <inertia ixx="0.001596" ixy="0" ixz="0" iyy="0.001607" iyz="0.000256" izz="0.000399"/>
    </inertial>
  </link>
  <link name="spherical_wrist_2_link">
    <inertial>
      <origin xyz="1e-06 -0.045483 -0.00965" rpy="0 0 0"/>
      <mass value="0.6781"/>
      <inertia ixx="0.001641" ixy="0" ixz="0" iyy="0.00041" iyz="-0.000278" izz="0.001641"/>
    </inertial>
  </link>
  <link name="bracelet_link">
    <inertial>
      <origin xyz="-0.000281 -0.011402 -0.029798" rpy="0 0 0"/>
      <mass value="0.5006"/>
      <inertia ixx="0.000587" ixy="3e-06" ixz="3e-06" iyy="0.000369" iyz="0.000118" izz="0.000609"/>
    </inertial>
  </link>
  <joint name="joint_1" type="continuous">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.15643" rpy="3.14159265359 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="0.8727"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="shoulder_link"/><child link="half_arm_1_link"/>
    <origin xyz="0 0.005375 -0.12838" rpy="1.570796326795 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.41" upper="2.41" effort="39" velocity="0.8727"/>
  </joint>
  <joint name="joint_3" type="continuous">
    <parent link="half_arm_1_link"/><child link="half_arm_2_link"/>
    <origin xyz="0 -0.21038 -0.006375" rpy="-1.570796326795 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="0.8727"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="half_arm_2_link"/><child link="forearm_link"/>
    <origin xyz="0 0.006375 -0.21038" rpy="1.570796326795 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.66" upper="2.66" effort="39" velocity="0.8727"/>
  </joint>
  <joint name="joint_5" type="continuous">
    <parent link="forearm_link"/><child link="spherical_wrist_1_link"/>
    <origin xyz="0 -0.20843 -0.006375" rpy="-1.570796326795 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="9" velocity="0.8727"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="spherical_wrist_1_link"/><child link="spherical_wrist_2_link"/>
    <origin xyz="0 0.00017505 -0.10593" rpy="1.570796326795 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.23" upper="2.23" effort="9" velocity="0.8727"/>
  </joint>
  <joint name="joint_7" type="continuous">
    <parent link="spherical_wrist_2_link"/><child link="bracelet_link"/>
    <origin xyz="0 -0.10593 -0.00017505" rpy="-1.570796326795 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="9" velocity="0.8727"/>
  </joint>
  <!-- tool flange frame (zero mass) -->
  <link name="end_effector_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="end_effector" type="fixed">
    <parent link="bracelet_link"/><child link="end_effector_link"/>
    <origin xyz="0 0 -0.061525" rpy="3.14159265359 0 0"/>
  </joint>
  <!-- Robotiq 2F-85: 0.925 kg (datasheet); COM and inertia: a 40 mm x 130 mm cylinder (estimate) -->
  <link name="gen3_gripper">
    <inertial>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <mass value="0.925"/>
      <inertia ixx="0.001672708333" ixy="0" ixz="0" iyy="0.001672708333" iyz="0" izz="0.00074"/>
    </inertial>
  </link>
  <joint name="gen3_gripper_mount" type="fixed">
    <parent link="end_effector_link"/><child link="gen3_gripper"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="gen3_left_finger">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="8.333333e-06" ixy="0" ixz="0" iyy="8.333333e-06" iyz="0" izz="3.333333e-06"/>
    </inertial>
  </link>
  <link name="gen3_right_finger">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="8.333333e-06" ixy="0" ixz="0" iyy="8.333333e-06" iyz="0" izz="3.333333e-06"/>
    </inertial>
  </link>
  <joint name="gen3_left_finger_joint" type="prismatic">
    <parent link="gen3_gripper"/><child link="gen3_left_finger"/>
    <origin xyz="0 0 0.13" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.0425" effort="235" velocity="0.15"/>
  </joint>
  <joint name="gen3_right_finger_joint" type="prismatic">
    <parent link="gen3_gripper"/><child link="gen3_right_finger"/>
    <origin xyz="0 0 0.13" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.0425" effort="235" velocity="0.15"/>
    <mimic joint="gen3_left_finger_joint" multiplier="1" offset="0"/>
  </joint>
  <!-- TCP between the fingertips, 0.15 m from the coupling (zero mass) -->
  <link name="gen3_tcp">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="gen3_tcp_joint" type="fixed">
    <parent link="gen3_gripper"/><child link="gen3_tcp"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
</robot>
