# expect: controller.torque_loop.derivative_filter_hz: out of range: got '600'; expected a number in (0, 500]
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller:
  stiffness: [100]
  torque_loop: {derivative_filter_hz: 600}
