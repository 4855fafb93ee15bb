# The chain to the right finger passes through its mimic joint: refused.
urdf: gripper_tree.urdf
tip_link: finger_right
task: position_3d
gravity_mps2: [0, 0, -9.81]
