# expect: joints[2].bus (joint 3): value 'nowhere': expected one of the buses (a)
robot: {model: ../../../../config/robots/paper_4link.yaml}
joint_bus_map:
  tick_rate_hz: 1000
  buses: [{name: a, uri: "loopback:x"}]
  joints:
    - {name: joint1, bus: a, drive_id: 1}
    - {name: joint2, bus: a, drive_id: 2}
    - {name: joint3, bus: nowhere, drive_id: 3}
    - {name: joint4, bus: a, drive_id: 4}
controller: {stiffness: [300, 300]}
lcm: {url: 'memq://'}
simulation:
  model: ../../../../config/robots/paper_4link.yaml
  joint_map: ../../../../config/sim/paper_4link_joints.yaml
  rate_hz: 1000
