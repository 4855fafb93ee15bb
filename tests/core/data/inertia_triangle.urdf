<?xml version="1.0"?>
<!-- Principal moments 0.01, 0.01, 0.05: 0.01 + 0.01 < 0.05, no rigid body has them. -->
<robot name="bad">
  <link name="base"/>
  <link name="link_1">
    <inertial><origin xyz="0 0 0.1"/><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.05"/></inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="link_1"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="10" velocity="2"/>
  </joint>
</robot>
