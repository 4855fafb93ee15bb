# expect: robot.model: wrong type: got [a.urdf, b.urdf]; expected a string
robot: {model: [a.urdf, b.urdf]}
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
