# The two-link planar arm of the paper's Fig. 1 (configurations A and B):
# L1 = 0.14 m, L2 = 0.12 m, |τ1| ≤ 3 N·m, |τ2| ≤ 2 N·m, task = x-y position.
#
# The paper gives no masses or inertias. The ones below are OUR CHOICE, picked
# to be plausible for an arm this size with these torque limits: aluminium-ish
# rods of radius 1 cm, m1 = 0.3 kg, m2 = 0.2 kg, centre of mass at mid-link,
# Izz = m L²/12 + m r²/4, Ixx = m r²/2. They only affect M(q); the paper's
# stiffness analysis does not use them.
#
# Gravity: the arm moves in a HORIZONTAL plane. Gravity points along -z,
# parallel to both joint axes, so it produces no joint torque: g(q) = 0.
# Velocity and position limits are also our choice (6 rad/s, ±170°).
name: paper_2link
kinematics: planar
task: planar_xy
gravity_mps2: [0.0, 0.0, -9.81]
joints:
  - name: joint1
    length_m: 0.14
    torque_limit_Nm: 3.0
    velocity_limit_radps: 6.0
    position_limits_rad: [-2.967, 2.967]
    link:
      mass_kg: 0.3
      com_m: [0.07, 0.0, 0.0]
      inertia_kgm2: [1.5e-5, 4.975e-4, 4.975e-4, 0.0, 0.0, 0.0]  # ixx, iyy, izz, ixy, ixz, iyz
  - name: joint2
    length_m: 0.12
    torque_limit_Nm: 2.0
    velocity_limit_radps: 6.0
    position_limits_rad: [-2.967, 2.967]
    link:
      mass_kg: 0.2
      com_m: [0.06, 0.0, 0.0]
      inertia_kgm2: [1.0e-5, 2.45e-4, 2.45e-4, 0.0, 0.0, 0.0]
