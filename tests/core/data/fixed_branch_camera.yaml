# fixed_branch_camera.urdf branches (the camera hangs off l4), so the tip is named.
urdf: fixed_branch_camera.urdf
tip_link: tool
task: pose_6d
gravity_mps2: [0.0, 0.0, -9.81]
