# expect: safety.stale_feedback_ticks: out of range: got '0'; expected an integer in [1, 1000]
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
safety: {stale_feedback_ticks: 0}
