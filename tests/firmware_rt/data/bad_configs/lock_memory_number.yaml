# expect: rt.lock_memory: wrong type: got '1'; expected true or false
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
rt: {lock_memory: 1}
