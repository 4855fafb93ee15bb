# The same branching URDF with an explicit tip: loads.
urdf: branch_with_tip.urdf
tip_link: left_2
task: position_3d
gravity_mps2: [0, 0, -9.81]
