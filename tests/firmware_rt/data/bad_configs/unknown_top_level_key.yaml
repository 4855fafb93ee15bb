# expect: controler: unknown key; expected one of: robot, joint_bus_map, controller
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controler:
  stiffness: [100, 100]
