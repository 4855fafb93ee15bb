# Kinova Gen3 7-DOF (kinova_gen3.urdf) with a Robotiq 2F-85, upright, the
# 6-D pose of the gripper TCP as the task. Joints 1, 3, 5, 7 are continuous.
name: kinova_gen3
urdf: kinova_gen3.urdf
base_link: base_link
tip_link: gen3_tcp
task: pose_6d
gravity_mps2: [0.0, 0.0, -9.81]
