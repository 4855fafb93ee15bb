# expect: limits.torque_rate_Nm_s: not finite: got '.inf'
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
limits: {torque_rate_Nm_s: .inf}
