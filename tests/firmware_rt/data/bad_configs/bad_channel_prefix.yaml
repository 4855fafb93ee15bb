# expect: lcm.channel_prefix: invalid prefix 'my arm'
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
lcm: {channel_prefix: 'my arm'}
