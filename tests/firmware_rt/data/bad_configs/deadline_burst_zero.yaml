# expect: safety.missed_deadline_burst: out of range: got '0'; expected an integer in [1, 100000]
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
safety: {missed_deadline_burst: 0}
