# expect: controller.damping_ratio: out of range: got '2.5'; expected a number in [0, 2]
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100], damping_ratio: 2.5}
