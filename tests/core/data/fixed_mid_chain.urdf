<?xml version="1.0"?>
<!-- A valid 5-DOF chain that exercises what the loader folds away: fixed
     joints mid-chain and at the end with rotated origins, inertial origins
     with rpy and products of inertia, a prismatic and a continuous joint,
     and no off-chain links. Compared against KDL in
     kdl_urdf_test.cpp; fixed_branch_camera.urdf is the same arm with a
     camera hung off l4 by a fixed joint. -->
<robot name="fixed_mid_chain">
  <link name="base">
    <inertial><origin xyz="0 0 0.05"/><mass value="3"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
  </link>
  <link name="l1">
    <inertial><origin xyz="0.01 0.02 0.1" rpy="0.1 0.2 0.3"/><mass value="1.2"/><inertia ixx="0.011" ixy="0.001" ixz="-0.0005" iyy="0.012" iyz="0.0007" izz="0.006"/></inertial>
  </link>
  <link name="adapter">
    <inertial><origin xyz="0.03 0 0.02" rpy="0 0.4 0"/><mass value="0.4"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.0015"/></inertial>
  </link>
  <link name="adapter2">
    <inertial><origin xyz="0 0.01 0.01"/><mass value="0.2"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0003"/></inertial>
  </link>
  <link name="l2">
    <inertial><origin xyz="0.15 0 0.01" rpy="0.3 -0.2 0.1"/><mass value="1.5"/><inertia ixx="0.004" ixy="-0.0002" ixz="0.0001" iyy="0.02" iyz="0" izz="0.021"/></inertial>
  </link>
  <link name="l3">
    <inertial><origin xyz="0 -0.05 0.1"/><mass value="0.8"/><inertia ixx="0.003" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="l4">
    <inertial><origin xyz="0.02 0.02 0.05" rpy="-0.5 0.1 0.7"/><mass value="0.6"/><inertia ixx="0.002" ixy="0.0001" ixz="0" iyy="0.0025" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="l5">
    <inertial><origin xyz="0 0 0.03"/><mass value="0.3"/><inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0002"/></inertial>
  </link>
  <link name="tool">
    <inertial><origin xyz="0 0 0.04"/><mass value="0.25"/><inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0001"/></inertial>
  </link>

  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="50" velocity="2"/>
  </joint>
  <joint name="f_adapter" type="fixed">
    <parent link="l1"/><child link="adapter"/>
    <origin xyz="0.02 0 0.2" rpy="0.3 0 -0.4"/>
  </joint>
  <joint name="f_adapter2" type="fixed">
    <parent link="adapter"/><child link="adapter2"/>
    <origin xyz="0 0.01 0.03" rpy="0 -0.2 0.1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="adapter2"/><child link="l2"/>
    <origin xyz="0 0 0.05" rpy="1.5707963 0 0"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-2" upper="2" effort="40" velocity="2"/>
  </joint>
  <joint name="j3" type="prismatic">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0.3 0 0" rpy="0 0.5 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.2" upper="0.2" effort="100" velocity="0.5"/>
  </joint>
  <joint name="j4" type="continuous">
    <parent link="l3"/><child link="l4"/>
    <origin xyz="0 0 0.2" rpy="-0.3 0.2 0.1"/><axis xyz="0 1 0"/>
    <limit effort="20" velocity="3"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="l4"/><child link="l5"/>
    <origin xyz="0.05 0 0.1"/><axis xyz="0 0 -1"/>
    <limit lower="-3" upper="3" effort="10" velocity="3"/>
  </joint>
  <joint name="f_tool" type="fixed">
    <parent link="l5"/><child link="tool"/>
    <origin xyz="0.01 0.02 0.08" rpy="0.2 0.3 -0.1"/>
  </joint>
</robot>
