# expect: rt.priority: wrong type: got '50.5'; expected an integer in [0, 99]
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
rt: {priority: 50.5}
