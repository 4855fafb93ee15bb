# KUKA LBR iiwa 14 R820 (kuka_iiwa14.urdf) with a Robotiq 2F-85, upright,
# the 6-D pose of the gripper TCP as the task.
name: kuka_iiwa14
urdf: kuka_iiwa14.urdf
base_link: iiwa_link_0
tip_link: iiwa_tcp
task: pose_6d
gravity_mps2: [0.0, 0.0, -9.81]
