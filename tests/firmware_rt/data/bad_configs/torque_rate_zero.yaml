# expect: limits.torque_rate_Nm_s: out of range: got '0'; expected a number in (0, 1e+06]
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
limits: {torque_rate_Nm_s: 0}
