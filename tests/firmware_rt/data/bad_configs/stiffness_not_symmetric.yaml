# expect: controller.stiffness: not symmetric: entry (1,2) = 50 but (2,1) = 10
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller:
  stiffness:
    - [500, 50]
    - [10, 500]
