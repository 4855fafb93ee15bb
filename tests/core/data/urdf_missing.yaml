# The named URDF does not exist.
urdf: no_such_robot.urdf
task: pose_6d
gravity_mps2: [0, 0, -9.81]
