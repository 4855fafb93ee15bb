# expect: not_yaml.yaml: line 3, column 14: not valid YAML: end of sequence flow not found
# names: not_yaml.yaml (the model file, which is where the error is)
robot: {model: ../bad_configs/not_yaml.yaml}
joint_bus_map: ../../../../config/sim/paper_4link_joints.yaml
controller: {stiffness: [300, 300]}
lcm: {url: 'memq://'}
simulation:
  model: ../../../../config/robots/paper_4link.yaml
  joint_map: ../../../../config/sim/paper_4link_joints.yaml
  rate_hz: 1000
