# expect: robot.model: file not found: 'no_such_robot.urdf'
robot: {model: no_such_robot.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
