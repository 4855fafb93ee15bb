# tip_link names a link that is not in the URDF.
urdf: branch_with_tip.urdf
tip_link: hand
task: position_3d
gravity_mps2: [0, 0, -9.81]
