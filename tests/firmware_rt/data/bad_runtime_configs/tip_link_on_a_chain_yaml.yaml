# expect: robot.tip_link: value 'link_9': this model is a planar chain YAML without links to choose
robot: {model: ../../../../config/robots/paper_4link.yaml, tip_link: link_9}
joint_bus_map: ../../../../config/sim/paper_4link_joints.yaml
controller: {stiffness: [300, 300]}
lcm: {url: 'memq://'}
simulation:
  model: ../../../../config/robots/paper_4link.yaml
  joint_map: ../../../../config/sim/paper_4link_joints.yaml
  rate_hz: 1000
