# expect: controller.torque_loop.k_tau: got 3 entries; expected one number or one per joint (4 joints in the model)
robot: {model: ../../../../config/robots/paper_4link.yaml}
joint_bus_map: ../../../../config/sim/paper_4link_joints.yaml
controller: {stiffness: [300, 300], torque_loop: {k_tau: [0.1, 0.1, 0.1]}}
lcm: {url: 'memq://'}
simulation:
  model: ../../../../config/robots/paper_4link.yaml
  joint_map: ../../../../config/sim/paper_4link_joints.yaml
  rate_hz: 1000
  initial_q: [0.3, 0.6, 0.6, 0.6]
