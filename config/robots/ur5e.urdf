<?xml version="1.0"?>
<!--
  Universal Robots UR5e (6 joints) with a Robotiq 2F-85 gripper, written for
  stiffrt from published figures; it is not UR's file.

  Sources:
  - Standard DH (d1 = 0.1625, a2 = -0.425, a3 = -0.3922, d4 = 0.1333,
    d5 = 0.0997, d6 = 0.0996 m; alpha = 90, 0, 0, 90, -90, 0 deg), link
    masses (3.761, 8.058, 2.846, 1.37, 1.3, 0.365 kg) and centres of mass
    in the DH frames: Universal Robots, "DH parameters for calculations of
    kinematics and dynamics" (support article). Inertia tensors are not in
    that table: they are estimates (solid cylinders along each link).
  - Joint range +-360 deg on every joint (the real arm's: no continuous
    joints), speed 180 deg/s, torque limits 150, 150, 150, 28, 28, 28 N·m
    (size-3 and size-1 joints): UR5e technical specifications / UR "max
    joint torques" support article.
  - URDF frames: link i is DH frame i-1 turned by q_i, so each COM and
    tensor is carried through Tz(d_i) Tx(a_i) Rx(alpha_i) into it.
  - Robotiq 2F-85: as for the iiwa and Gen3 files (0.925 kg datasheet;
    COM/inertia, finger masses and the TCP 0.15 m past the coupling
    estimated; the right finger a <mimic>).
  - Frames with zero mass: flange and ur5e_tcp. Chain: base_link to ur5e_tcp.
-->
<robot name="ur5e">
  <!-- base: its inertia never enters the arm dynamics -->
  <link name="base_link"/>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 -0.00193 0.13689" rpy="0 0 0"/>
      <mass value="3.761"/>
      <inertia ixx="0.010436775" ixy="0" ixz="0" iyy="0.010436775" iyz="0" izz="0.0067698"/>
    </inertial>
  </link>
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="-0.2125 0 0.11336" rpy="0 0 0"/>
      <mass value="8.058"/>
      <inertia ixx="0.0145044" ixy="0" ixz="0" iyy="0.1285418875" iyz="0" izz="0.1285418875"/>
    </inertial>
  </link>
  <link name="forearm_link">
    <inertial>
      <origin xyz="-0.2422 0 0.0265" rpy="0 0 0"/>
      <mass value="2.846"/>
      <inertia ixx="0.0035575" ixy="0" ixz="0" iyy="0.038222728667" iyz="0" izz="0.038222728667"/>
    </inertial>
  </link>
  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 -0.01634 0.1315" rpy="0 0 0"/>
      <mass value="1.37"/>
      <inertia ixx="0.0023375625" ixy="0" ixz="0" iyy="0.0023375625" iyz="0" izz="0.001387125"/>
    </inertial>
  </link>
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0.01634 0.0979" rpy="0 0 0"/>
      <mass value="1.3"/>
      <inertia ixx="0.002218125" ixy="0" ixz="0" iyy="0.002218125" iyz="0" izz="0.00131625"/>
    </inertial>
  </link>
  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 0 0.098441" rpy="0 0 0"/>
      <mass value="0.365"/>
      <inertia ixx="0.000233447917" ixy="0" ixz="0" iyy="0.000233447917" iyz="0" izz="0.0003695625"/>
    </inertial>
  </link>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530718" upper="6.28318530718" effort="150" velocity="3.14159265359"/>
  </joint>
  <joint name="upper_arm_joint" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0.1625" rpy="1.570796326795 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530718" upper="6.28318530718" effort="150" velocity="3.14159265359"/>
  </joint>
  <joint name="forearm_joint" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530718" upper="6.28318530718" effort="150" velocity="3.14159265359"/>
  </joint>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="-0.3922 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530718" upper="6.28318530718" effort="28" velocity="3.14159265359"/>
  </joint>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <origin xyz="0 0 0.1333" rpy="1.570796326795 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530718" upper="6.28318530718" effort="28" velocity="3.14159265359"/>
  </joint>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/><child link="wrist_3_link"/>
    <origin xyz="0 0 0.0997" rpy="-1.570796326795 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530718" upper="6.28318530718" effort="28" velocity="3.14159265359"/>
  </joint>
  <!-- tool flange frame (zero mass), DH frame 6 -->
  <link name="flange">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="flange_joint" type="fixed">
    <parent link="wrist_3_link"/><child link="flange"/>
    <origin xyz="0 0 0.0996" rpy="0 0 0"/>
  </joint>
  <!-- Robotiq 2F-85: 0.925 kg (datasheet); COM and inertia: a 40 mm x 130 mm cylinder (estimate) -->
  <link name="ur5e_gripper">
    <inertial>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <mass value="0.925"/>
      <inertia ixx="0.001672708333" ixy="0" ixz="0" iyy="0.001672708333" iyz="0" izz="0.00074"/>
    </inertial>
  </link>
  <joint name="ur5e_gripper_mount" type="fixed">
    <parent link="flange"/><child link="ur5e_gripper"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ur5e_left_finger">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="8.333333e-06" ixy="0" ixz="0" iyy="8.333333e-06" iyz="0" izz="3.333333e-06"/>
    </inertial>
  </link>
  <link name="ur5e_right_finger">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="8.333333e-06" ixy="0" ixz="0" iyy="8.333333e-06" iyz="0" izz="3.333333e-06"/>
    </inertial>
  </link>
  <joint name="ur5e_left_finger_joint" type="prismatic">
    <parent link="ur5e_gripper"/><child link="ur5e_left_finger"/>
    <origin xyz="0 0 0.13" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.0425" effort="235" velocity="0.15"/>
  </joint>
  <joint name="ur5e_right_finger_joint" type="prismatic">
    <parent link="ur5e_gripper"/><child link="ur5e_right_finger"/>
    <origin xyz="0 0 0.13" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.0425" effort="235" velocity="0.15"/>
    <mimic joint="ur5e_left_finger_joint" multiplier="1" offset="0"/>
  </joint>
  <!-- TCP between the fingertips, 0.15 m from the coupling (zero mass) -->
  <link name="ur5e_tcp">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="ur5e_tcp_joint" type="fixed">
    <parent link="ur5e_gripper"/><child link="ur5e_tcp"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
</robot>
