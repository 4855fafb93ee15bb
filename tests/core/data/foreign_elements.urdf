<?xml version="1.0"?>
<!-- The two-joint arm of frame_links.urdf dressed the way tool-specific
     descriptions are: a drake: namespace (attributes and elements), <gazebo>,
     <transmission>, <ros2_control>, visual/collision meshes and materials.
     None of it is kinematics or inertia; all of it is ignored. -->
<robot name="frames" xmlns:drake="http://drake.mit.edu" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
  <link name="base">
    <visual><geometry><mesh filename="package://some_description/meshes/base.dae"/></geometry><material name="grey"/></visual>
    <collision><geometry><mesh filename="package://some_description/meshes/base.stl" scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="link_1">
    <inertial><origin xyz="0 0 0.1"/><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial>
    <visual><geometry><mesh filename="file:///opt/meshes/link_1.obj"/></geometry></visual>
    <collision><geometry><cylinder radius="0.05" length="0.2"/></geometry><drake:proximity_properties><drake:compliant_hydroelastic/></drake:proximity_properties></collision>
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
    <drake:rotor_inertia value="0.0001"/><drake:gear_ratio value="100"/>
    <safety_controller soft_lower_limit="-1.9" soft_upper_limit="1.9" k_position="100" k_velocity="40"/>
  </joint>
  <joint name="j2" type="revolute" drake:ignored_attribute="1">
    <parent link="link_1"/><child link="link_2"/><origin xyz="0 0 0.2"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="10" velocity="2"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="j_flange" type="fixed">
    <parent link="link_2"/><child link="flange"/><origin xyz="0.25 0 0"/>
  </joint>
  <joint name="j_tcp" type="fixed">
    <parent link="flange"/><child link="tcp"/><origin xyz="0 0 0.1" rpy="0 1.5707963267948966 0"/>
  </joint>
  <drake:collision_filter_group name="arm"><drake:member link="link_1"/><drake:member link="link_2"/></drake:collision_filter_group>
  <transmission name="t1">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="j1"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="m1"><mechanicalReduction>100</mechanicalReduction></actuator>
  </transmission>
  <gazebo reference="link_1"><material>Gazebo/Grey</material><selfCollide>false</selfCollide></gazebo>
  <gazebo><plugin name="gazebo_ros2_control" filename="libgazebo_ros2_control.so"/></gazebo>
  <ros2_control name="arm" type="system">
    <hardware><plugin>mock_components/GenericSystem</plugin></hardware>
    <joint name="j1"><command_interface name="effort"/><state_interface name="position"/></joint>
  </ros2_control>
</robot>
