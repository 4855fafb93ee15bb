# expect: robot: missing required section
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
