# expect: safety: got '5'; expected a mapping of keys
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
safety: 5
