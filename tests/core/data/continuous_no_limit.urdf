<?xml version="1.0"?>
<!-- A continuous joint without limit has no torque limit. -->
<robot name="bad">
  <link name="base">
    <inertial><origin xyz="0 0 0.1"/><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial>
  </link>
  <link name="link_1">
    <inertial><origin xyz="0 0 0.1"/><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial>
  </link>
  <joint name="j_cont" type="continuous">
    <parent link="base"/><child link="link_1"/><axis xyz="0 0 1"/>
  </joint>
</robot>
