# expect: line 6: key 'stiffness' given twice (first at line 5); expected each key at most once per mapping
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller:
  stiffness: [100, 100]
  stiffness: [5, 5]
