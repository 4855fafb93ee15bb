# expect: lcm.url: unsupported LCM URL 'http://localhost'
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
lcm: {url: 'http://localhost'}
