# expect: controller.stiffness[1]: wrong type: got 'stiff'; expected a list of numbers
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller:
  stiffness: [100, stiff]
