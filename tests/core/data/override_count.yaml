# Two torque limits for a three-joint chain.
urdf: branch_with_tip.urdf
tip_link: left_2
task: position_3d
gravity_mps2: [0, 0, -9.81]
overrides:
  torque_limits_Nm: [1, 2, 3]
