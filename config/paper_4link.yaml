# The paper's four-link redundant example (Sec. V-A, Fig. 5–7), ready for
# stiffrt-analyze:
#   stiffrt-analyze optimize --config config/paper_4link.yaml --pose A
# Schema: see config/paper_2link.yaml.
robot: robots/paper_4link.yaml
# "Kcdes is considered similar to the 2-link example": [[1, 0.2], [0.2, 2]] kN/m.
stiffness_N_per_m: [[1000.0, 200.0], [200.0, 2000.0]]
# Fig. 7: the disturbance is applied along x.
direction: [1.0, 0.0]
resolution: dyn
# The paper does not list the joint angles of Fig. 6; these starting poses are
# OUR CHOICE: bent, non-singular, end effector well inside the workspace.
configurations:
  A: [60.0, -30.0, -40.0, -50.0]
  D: [-20.0, 70.0, 40.0, 30.0]
