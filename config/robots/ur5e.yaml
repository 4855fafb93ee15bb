# Universal Robots UR5e (ur5e.urdf) with a Robotiq 2F-85, upright. Six
# joints and a 3-D position task at the gripper TCP: three degrees of
# redundancy for the nullspace optimisation.
name: ur5e
urdf: ur5e.urdf
base_link: base_link
tip_link: ur5e_tcp
task: position_3d
gravity_mps2: [0.0, 0.0, -9.81]
