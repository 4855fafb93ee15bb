# expect: rt.prefault_stack_bytes: out of range: got '100000000'; expected an integer in [0, 67108864]
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
rt: {prefault_stack_bytes: 100000000}
