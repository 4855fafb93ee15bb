# expect: controller.damping_ratio: not finite: got '.nan'
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller:
  stiffness: [100]
  damping_ratio: .nan
