# expect: controller: missing required section
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
