# expect: controller.stiffness: wrong shape
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller:
  stiffness: [1, 1, 1, 1, 1, 1, 1]
