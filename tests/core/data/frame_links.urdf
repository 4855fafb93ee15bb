<?xml version="1.0"?>
<!-- Two revolute joints, then zero-mass frame links as published arm
     descriptions have them: a flange with <mass value="0"/> and zero inertia,
     and a TCP with no <inertial> at all. Both are frames: lumped, adding nothing. -->
<robot name="frames">
  <link name="base"/>
  <link name="link_1">
    <inertial><origin xyz="0 0 0.1"/><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial>
  </link>
  <link name="link_2">
    <inertial><origin xyz="0.1 0 0"/><mass value="2.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial>
  </link>
  <link name="flange">
    <inertial><origin xyz="0 0 0"/><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <link name="tcp"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="link_1"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="10" velocity="2"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="link_1"/><child link="link_2"/><origin xyz="0 0 0.2"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="10" velocity="2"/>
  </joint>
  <joint name="j_flange" type="fixed">
    <parent link="link_2"/><child link="flange"/><origin xyz="0.25 0 0"/>
  </joint>
  <joint name="j_tcp" type="fixed">
    <parent link="flange"/><child link="tcp"/><origin xyz="0 0 0.1" rpy="0 1.5707963267948966 0"/>
  </joint>
</robot>
