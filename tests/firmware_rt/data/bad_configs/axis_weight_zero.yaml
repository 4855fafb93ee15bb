# expect: controller.nullspace.axis_weights[1]: out of range: got '0'; expected a number in (0, 1e+06]
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100, 100], nullspace: {axis_weights: [1, 0]}}
