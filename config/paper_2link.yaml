# The paper's two-link example (Fig. 1–4), ready for stiffrt-analyze:
#   stiffrt-analyze region --config config/paper_2link.yaml --pose A
#   stiffrt-analyze sweep  --config config/paper_2link.yaml --poses A,B
# Analysis config schema (strict: any other key is an error):
#   robot              model file (URDF or model YAML), relative to this file
#   stiffness_N_per_m  Kc, m x m rows (N/m; N·m/rad for rotation rows)
#   direction          default disturbance direction (m components)
#   resolution         pinv | dyn: redundancy resolution of the SFR march
#   configurations     named poses, joint angles in degrees
robot: robots/paper_2link.yaml
# Kcd = [[1, 0.2], [0.2, 2]] kN/m (Sec. II), in N/m.
stiffness_N_per_m: [[1000.0, 200.0], [200.0, 2000.0]]
# Fig. 2: the end effector is pushed along −y.
direction: [0.0, -1.0]
configurations:
  A: [10.0, 110.0]   # q_A of Fig. 1
  B: [31.0, 59.0]    # q_B of Fig. 1
