# expect: controller.stiffness: missing required key
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller:
  damping_ratio: 0.5
