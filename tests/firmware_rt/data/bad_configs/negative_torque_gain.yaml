# expect: controller.torque_loop.k_tau[1]: out of range: got '-0.1'; expected a number in [0, 100]
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller:
  stiffness: [100]
  torque_loop: {k_tau: [0.2, -0.1]}
