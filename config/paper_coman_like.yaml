# The paper's COMAN experiment (Sec. V-B, Fig. 8/9) on a 7-DOF arm of the
# ready set: a 6-D task (one degree of redundancy) with the diagonal
# stiffness [2.5, 2.5, 2.5 kN/m, 0.25, 0.25, 0.25 kN·m/rad], joint torque
# limits at one third of nominal, the disturbance along y.
#   stiffrt-analyze optimize --config config/paper_coman_like.yaml --pose A --svg out.svg
# Schema: see config/paper_2link.yaml.
robot: robots/kuka_iiwa14_third_torque.yaml
stiffness_N_per_m:
  - [2500, 0, 0, 0, 0, 0]
  - [0, 2500, 0, 0, 0, 0]
  - [0, 0, 2500, 0, 0, 0]
  - [0, 0, 0, 250, 0, 0]
  - [0, 0, 0, 0, 250, 0]
  - [0, 0, 0, 0, 0, 250]
direction: [0.0, 1.0, 0.0]
# The paper gives no joint angles for COMAN; this asymmetric, bent starting
# pose is OUR CHOICE (a symmetric one, q1 = q3 = q5 = q7 = 0, is a stationary
# point of sigma along y and the optimisation would not move).
configurations:
  A: [45.0, 30.0, -45.0, -90.0, -30.0, 45.0, 20.0]
