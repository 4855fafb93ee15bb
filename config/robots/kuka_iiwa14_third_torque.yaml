# The KUKA LBR iiwa 14 of kuka_iiwa14.yaml with every joint torque limit at
# one third of its nominal value (320, 320, 176, 176, 110, 40, 40 N·m / 3),
# as the paper ran its COMAN arm (Sec. V-B) to make the configuration matter.
name: kuka_iiwa14_third_torque
urdf: kuka_iiwa14.urdf
base_link: iiwa_link_0
tip_link: iiwa_tcp
task: pose_6d
gravity_mps2: [0.0, 0.0, -9.81]
overrides:
  torque_limits_Nm: [106.667, 106.667, 58.667, 58.667, 36.667, 13.333, 13.333]
