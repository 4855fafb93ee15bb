# Only the required keys; everything else takes its default.
robot: {model: models/planar_2link.urdf}
joint_bus_map: models/planar_2link.urdf   # any existing file; the drivers parse it later
controller:
  stiffness: [500, 500, 500]
