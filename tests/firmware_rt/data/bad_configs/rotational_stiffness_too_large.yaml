# expect: controller.stiffness: diagonal entry (4,4) = 5000 N·m/rad exceeds the bound 1000 (limits.rotational_stiffness_max_Nm_rad)
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller:
  stiffness: [1000, 1000, 1000, 5000, 50, 50]
