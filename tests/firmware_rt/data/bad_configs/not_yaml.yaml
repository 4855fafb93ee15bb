# expect: line 3, column 14: not valid YAML: end of sequence flow not found
robot: {model: [unclosed
joint_bus_map: x
