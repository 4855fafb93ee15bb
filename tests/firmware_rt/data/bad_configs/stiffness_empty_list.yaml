# expect: controller.stiffness: wrong shape: got []
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: []}
