# expect: controller.stiffness: not positive definite: smallest eigenvalue is -100
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller:
  stiffness:
    - [100, 200]
    - [200, 100]
