# expect: rt.cpu: out of range: got '-2'; expected an integer in [-1, 1023]
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
rt: {cpu: -2}
