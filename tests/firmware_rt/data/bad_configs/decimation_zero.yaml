# expect: lcm.joint_state_decimation: out of range: got '0'; expected an integer in [1, 10000]
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
lcm: {joint_state_decimation: 0}
