# expect: controller.nullspace.gian: unknown key; expected one of: gain, damping_Nms_rad, axis_weights
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller:
  stiffness: [100, 100]
  nullspace: {gian: 1.0}
