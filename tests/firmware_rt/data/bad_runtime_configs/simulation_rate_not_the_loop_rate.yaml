# expect: simulation.rate_hz: got 500.000000; expected the loop rate loop.rate_hz = 1000.000000
robot: {model: ../../../../config/robots/paper_4link.yaml}
joint_bus_map: ../../../../config/sim/paper_4link_joints.yaml
controller: {stiffness: [300, 300]}
lcm: {url: 'memq://'}
simulation:
  model: ../../../../config/robots/paper_4link.yaml
  joint_map: ../../../../config/sim/paper_4link_joints.yaml
  rate_hz: 500
  initial_q: [0.3, 0.6, 0.6, 0.6]
