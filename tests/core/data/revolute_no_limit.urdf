<?xml version="1.0"?>
<!-- A revolute joint with no <limit> element at all. -->
<robot name="bad">
  <link name="base"/>
  <link name="link_1">
    <inertial><origin xyz="0 0 0.1"/><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial>
  </link>
  <joint name="j_rev" type="revolute">
    <parent link="base"/><child link="link_1"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
  </joint>
</robot>
