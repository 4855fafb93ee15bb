# expect: controller.stiffness: diagonal entry (1,1) = 20000 N/m exceeds the bound 10000
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller:
  stiffness: [20000, 100]
