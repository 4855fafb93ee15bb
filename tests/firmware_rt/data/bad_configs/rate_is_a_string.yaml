# expect: loop.rate_hz: wrong type: got 'fast'; expected a number in [1, 10000]
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
loop: {rate_hz: fast}
