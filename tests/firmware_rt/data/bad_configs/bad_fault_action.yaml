# expect: safety.fault_action: unknown value 'brake'; expected damping_only or zero_torque
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
safety: {fault_action: brake}
