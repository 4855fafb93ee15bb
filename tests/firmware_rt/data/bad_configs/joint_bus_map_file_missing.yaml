# expect: joint_bus_map: file not found: 'no_such_map.yaml'
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: no_such_map.yaml
controller: {stiffness: [100]}
