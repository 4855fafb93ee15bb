# expect: joint_bus_map: missing required key; expected a path to a joint↔bus map file or an inline mapping
robot: {model: ../models/planar_2link.urdf}
controller: {stiffness: [100]}
