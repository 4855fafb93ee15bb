<?xml version="1.0"?>
<!-- An arm that ends in a hand with two fingers (the right one mimics the
     left) and a zero-mass TCP frame: three leaves below the base. Also a
     'world' root above the base (as many published descriptions have). -->
<robot name="gripper_tree">
  <link name="world"/>
  <link name="base">
    <inertial><origin xyz="0 0 0.05"/><mass value="3.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial>
  </link>
  <link name="link_1">
    <inertial><origin xyz="0 0 0.1"/><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial>
  </link>
  <link name="link_2">
    <inertial><origin xyz="0 0 0.1"/><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial>
  </link>
  <link name="hand">
    <inertial><origin xyz="0 0 0.02"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="finger_left">
    <inertial><origin xyz="0 0 0.01"/><mass value="0.02"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
  </link>
  <link name="finger_right">
    <inertial><origin xyz="0 0 0.01"/><mass value="0.02"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
  </link>
  <link name="tcp"><inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="j_world" type="fixed"><parent link="world"/><child link="base"/></joint>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="link_1"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="10" velocity="2"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="link_1"/><child link="link_2"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="8" velocity="2"/>
  </joint>
  <joint name="j_hand" type="fixed"><parent link="link_2"/><child link="hand"/><origin xyz="0 0 0.3"/></joint>
  <joint name="j_finger_left" type="prismatic">
    <parent link="hand"/><child link="finger_left"/><origin xyz="0 0.01 0.05"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <joint name="j_finger_right" type="prismatic">
    <parent link="hand"/><child link="finger_right"/><origin xyz="0 -0.01 0.05"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
    <mimic joint="j_finger_left" multiplier="1" offset="0"/>
  </joint>
  <joint name="j_tcp" type="fixed"><parent link="hand"/><child link="tcp"/><origin xyz="0 0 0.1"/></joint>
</robot>
