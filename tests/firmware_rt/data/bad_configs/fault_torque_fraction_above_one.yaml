# expect: safety.fault_torque_fraction: out of range: got '1.5'; expected a number in (0, 1]
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
safety: {fault_torque_fraction: 1.5}
