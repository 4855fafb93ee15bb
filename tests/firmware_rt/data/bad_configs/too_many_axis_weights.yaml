# expect: controller.nullspace.axis_weights: too many weights: got 3
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller:
  stiffness: [100, 100]
  nullspace: {axis_weights: [1, 1, 1]}
