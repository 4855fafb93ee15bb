# Franka Emika Panda (franka_panda.urdf), upright on the floor, the 6-D pose
# of the TCP between the fingertips as the task. The URDF branches into two
# fingers and the TCP below the hand; the chain is chosen here.
name: franka_panda
urdf: franka_panda.urdf
base_link: panda_link0
tip_link: panda_hand_tcp
task: pose_6d
gravity_mps2: [0.0, 0.0, -9.81]
