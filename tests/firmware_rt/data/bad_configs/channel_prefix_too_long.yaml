# expect: lcm.channel_prefix: invalid prefix 'ABCDEFGHIJKLMNOPQRSTUVWXYZ_0123456789'; expected at most 32 characters
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
lcm: {channel_prefix: ABCDEFGHIJKLMNOPQRSTUVWXYZ_0123456789}
