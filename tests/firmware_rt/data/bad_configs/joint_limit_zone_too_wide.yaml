# expect: controller.nullspace.joint_limit_zone_rad: out of range: got '1.5'; expected a number in [0, 1]
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100], nullspace: {joint_limit_zone_rad: 1.5}}
