# OpenArm v1.0, the right arm (on can0; openarm_v1_left.yaml is the other arm)
# (openarm_v1_right.urdf: sources in its header), on the bimanual body's mount, the
# hand lumped at its flange with the fingers closed; the 6-D pose of the hand TCP as the task.
name: openarm_v1_right
urdf: openarm_v1_right.urdf
base_link: base_link
tip_link: openarm_tcp
task: pose_6d
gravity_mps2: [0.0, 0.0, -9.81]
