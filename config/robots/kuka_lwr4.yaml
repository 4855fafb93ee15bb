# The KUKA LWR 4-like arm of kuka_lwr4.urdf, mounted upright, with the full
# 6-D pose of the flange as the task (the paper's Sec. V-C experiment).
# Loading kuka_lwr4.urdf directly gives the same model (these are the
# defaults for a bare URDF); this file states the choices explicitly.
name: kuka_lwr4
urdf: kuka_lwr4.urdf
base_link: lwr_base
tip_link: lwr_flange
task: pose_6d
gravity_mps2: [0.0, 0.0, -9.81]
