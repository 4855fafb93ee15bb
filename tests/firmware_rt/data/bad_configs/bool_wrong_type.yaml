# expect: lcm.command_channel_enabled: wrong type: got 'maybe'; expected true or false
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
lcm: {command_channel_enabled: maybe}
