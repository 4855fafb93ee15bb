# Broken YAML: an unclosed flow sequence.
kinematics: planar
task: [planar_xy
