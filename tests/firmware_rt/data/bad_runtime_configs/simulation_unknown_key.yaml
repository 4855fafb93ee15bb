# expect: (simulation): gravity_boost: value '2': expected one of the known keys
robot: {model: ../../../../config/robots/paper_4link.yaml}
joint_bus_map: ../../../../config/sim/paper_4link_joints.yaml
controller: {stiffness: [300, 300]}
lcm: {url: 'memq://'}
simulation:
  model: ../../../../config/robots/paper_4link.yaml
  joint_map: ../../../../config/sim/paper_4link_joints.yaml
  rate_hz: 1000
  initial_q: [0.3, 0.6, 0.6, 0.6]
  gravity_boost: 2
