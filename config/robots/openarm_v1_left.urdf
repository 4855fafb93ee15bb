<?xml version="1.0"?>
<!--
  OpenArm v1.0 (Enactic), the left arm of the bimanual robot, 7 revolute
  joints, with the OpenArm hand lumped into one rigid body at the tool flange;
  written for stiffrt from the published figures, it is not Enactic's file.

  Sources: enactic/openarm_description at commit
  af6f03580664c2ee21a0f353fe5dfa9149f0eea0 (2025-07-23):
  - config/arm/v10/kinematics.yaml (joint origins), kinematics_offset.yaml
    (joint 2 rolled by -1·pi/2), joint_limits.yaml (ranges, speeds,
    efforts), inertials.yaml (masses, centres of mass, inertia tensors);
  - urdf/arm/openarm_arm.xacro (axes, the left arm's reflect = -1: centre
    of mass y and joint 2 roll times reflect, joint 7 axis (0, reflect, 0);
    the macro passes no reflect for link4, so its centre of mass is not
    mirrored; inertia tensors are never mirrored; limit offsets: joint 2
    [lower, upper]·reflect - pi/2, joint 1 - 2.094396 rad);
  - urdf/robot/v10.urdf.xacro (the left arm's mount on the body:
    xyz 0 0.031 0.698, rpy -1.5708 0 0; base_link is the body frame,
    z up, the torso itself not modelled);
  - urdf/ee/openarm_hand.xacro, openarm_hand_arguments.xacro and
    config/hand/openarm_hand/inertials.yaml (hand at link8 + (0, -0.025,
    0.1001), TCP 0.08 m further along z, hand 0.3 kg, fingers 0.036 kg each
    on prismatic joints at (0, 0, 0.015) and (0, 0.012, 0.015), 0..0.044 m).
  The gripper is lumped as one load: hand and both fingers rigid at opening
  0 (fingers closed, both finger joints at 0), 0.3721 kg, its centre of mass
  and its inertia about it by the parallel-axis theorem from the three
  bodies. A joint-motor's rotor inertia (armature) is not in the source; the
  simulator adds it from its own config.
  Motors (enactic/openarm_can, OpenArm docs): joints 1-2 DM8009, 3-4 DM4340,
  5-7 DM4310 (efforts 40, 27, 7 N·m here are the description's, below the
  motors' 54 / 28 / 10 N·m peaks). Chain: base_link to openarm_tcp.
  The right arm is config/robots/openarm_v1_right.urdf (mirror image).
-->
<robot name="openarm_v1_left">
  <link name="base_link"/>
  <joint name="openarm_mount_joint" type="fixed">
    <parent link="base_link"/>
    <child link="openarm_link0"/>
    <origin xyz="0 0.031 0.698" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="openarm_link0">
    <inertial>
      <origin xyz="-0.0009483362816 -0.000158020702 0.03076860288" rpy="0 0 0"/>
      <mass value="1.143228494"/>
      <inertia ixx="0.001128" ixy="-4e-06" ixz="-3.3e-05" iyy="0.000962" iyz="-7e-06" izz="0.00147"/>
    </inertial>
  </link>
  <link name="openarm_link1">
    <inertial>
      <origin xyz="0.001146765791 -3.319987657e-05 0.05395284381" rpy="0 0 0"/>
      <mass value="1.141668465"/>
      <inertia ixx="0.001567" ixy="-1e-06" ixz="-2.9e-05" iyy="0.001273" iyz="1e-06" izz="0.001016"/>
    </inertial>
  </link>
  <link name="openarm_link2">
    <inertial>
      <origin xyz="0.008396291824 2.014510203e-08 0.03256649301" rpy="0 0 0"/>
      <mass value="0.2775092746"/>
      <inertia ixx="0.000359" ixy="1e-06" ixz="-0.000109" iyy="0.000376" iyz="1e-06" izz="0.000232"/>
    </inertial>
  </link>
  <link name="openarm_link3">
    <inertial>
      <origin xyz="-0.0021047521 -0.0005549085043 0.08847470546" rpy="0 0 0"/>
      <mass value="1.073863338"/>
      <inertia ixx="0.004372" ixy="1e-06" ixz="1.1e-05" iyy="0.004319" iyz="-3.6e-05" izz="0.000661"/>
    </inertial>
  </link>
  <link name="openarm_link4">
    <inertial>
      <origin xyz="-0.002900683107 -0.03030575827 0.06339637422" rpy="0 0 0"/>
      <mass value="0.5598534567"/>
      <inertia ixx="0.000623" ixy="-1e-06" ixz="-1.9e-05" iyy="0.000511" iyz="3.8e-05" izz="0.000334"/>
    </inertial>
  </link>
  <link name="openarm_link5">
    <inertial>
      <origin xyz="-0.003049665024 -0.0008866902457 0.04307980302" rpy="0 0 0"/>
      <mass value="0.5506588026"/>
      <inertia ixx="0.000423" ixy="-8e-06" ixz="6e-06" iyy="0.000445" iyz="-6e-06" izz="0.000324"/>
    </inertial>
  </link>
  <link name="openarm_link6">
    <inertial>
      <origin xyz="-0.03713658701 -0.0003323052834 -9.498374522e-05" rpy="0 0 0"/>
      <mass value="0.3852027732"/>
      <inertia ixx="0.000143" ixy="1e-06" ixz="1e-06" iyy="0.000157" iyz="1e-06" izz="0.000159"/>
    </inertial>
  </link>
  <link name="openarm_link7">
    <inertial>
      <origin xyz="6.875510271e-05 -0.01266175251 0.0695194541" rpy="0 0 0"/>
      <mass value="0.3859771327"/>
      <inertia ixx="0.000639" ixy="1e-06" ixz="1e-06" iyy="0.000497" iyz="8.9e-05" izz="0.000342"/>
    </inertial>
  </link>
  <joint name="openarm_joint1" type="revolute">
    <parent link="openarm_link0"/>
    <child link="openarm_link1"/>
    <origin xyz="0 0 0.0625" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.490659" upper="1.396263" velocity="16.754666" effort="40"/>
  </joint>
  <joint name="openarm_joint2" type="revolute">
    <parent link="openarm_link1"/>
    <child link="openarm_link2"/>
    <origin xyz="-0.0301 0 0.06" rpy="-1.570796327 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-3.316125327" upper="0.1745326732" velocity="16.754666" effort="40"/>
  </joint>
  <joint name="openarm_joint3" type="revolute">
    <parent link="openarm_link2"/>
    <child link="openarm_link3"/>
    <origin xyz="0.0301 0 0.06625" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.570796" upper="1.570796" velocity="5.445426" effort="27"/>
  </joint>
  <joint name="openarm_joint4" type="revolute">
    <parent link="openarm_link3"/>
    <child link="openarm_link4"/>
    <origin xyz="0 0.0315 0.15375" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.443461" velocity="5.445426" effort="27"/>
  </joint>
  <joint name="openarm_joint5" type="revolute">
    <parent link="openarm_link4"/>
    <child link="openarm_link5"/>
    <origin xyz="0 -0.0315 0.0955" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.570796" upper="1.570796" velocity="20.943946" effort="7"/>
  </joint>
  <joint name="openarm_joint6" type="revolute">
    <parent link="openarm_link5"/>
    <child link="openarm_link6"/>
    <origin xyz="0.0375 0 0.1205" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.785398" upper="0.785398" velocity="20.943946" effort="7"/>
  </joint>
  <joint name="openarm_joint7" type="revolute">
    <parent link="openarm_link6"/>
    <child link="openarm_link7"/>
    <origin xyz="-0.0375 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.570796" upper="1.570796" velocity="20.943946" effort="7"/>
  </joint>
  <link name="openarm_link8"/>
  <joint name="openarm_joint8" type="fixed">
    <parent link="openarm_link7"/>
    <child link="openarm_link8"/>
    <origin xyz="1e-06 0.0205 0" rpy="0 0 0"/>
  </joint>
  <link name="openarm_hand">
    <inertial>
      <origin xyz="0.001249641066 0.002774634928 0.02247975693" rpy="0 0 0"/>
      <mass value="0.3720509069"/>
      <inertia ixx="0.000162618611" ixy="1.500430721e-06" ixz="-3.736252648e-06" iyy="0.0002759269089" iyz="-1.175708311e-06" izz="0.0002130299125"/>
    </inertial>
  </link>
  <joint name="openarm_hand_joint" type="fixed">
    <parent link="openarm_link8"/>
    <child link="openarm_hand"/>
    <origin xyz="0 -0.025 0.1001" rpy="0 0 0"/>
  </joint>
  <link name="openarm_tcp"/>
  <joint name="openarm_tcp_joint" type="fixed">
    <parent link="openarm_hand"/>
    <child link="openarm_tcp"/>
    <origin xyz="0 0 0.08" rpy="0 0 0"/>
  </joint></robot>
