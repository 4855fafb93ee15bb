# expect: controller.stiffness: duplicate key; expected each key at most once per section
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller:
  stiffness: [100, 100]
  stiffness: [5, 5]
