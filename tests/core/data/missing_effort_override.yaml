# The YAML gives the torque limits that missing_effort.urdf lacks: loads.
urdf: missing_effort.urdf
task: position_3d
gravity_mps2: [0, 0, -9.81]
overrides:
  torque_limits_Nm: [12, 7]
