# expect: robot.tip_link: wrong type: got [a, b]; expected a string
robot: {model: ../models/planar_2link.urdf, tip_link: [a, b]}
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
