# expect: controller.stiffness: not positive definite: smallest eigenvalue is -5
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100, -5]}
