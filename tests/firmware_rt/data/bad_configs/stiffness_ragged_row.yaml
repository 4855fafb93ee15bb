# expect: controller.stiffness[1]: row has wrong length: got [100, 0, 0]; expected a row of 2 numbers
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller:
  stiffness:
    - [100, 0]
    - [100, 0, 0]
