# The four-link planar redundant arm of the paper's Sec. V-A (Fig. 5/6):
# four links of 0.2 m, |τ1| ≤ 5, |τ2| ≤ 4, |τ3| ≤ 3, |τ4| ≤ 2 N·m; the task
# is the end-effector position in the plane only (m = 2, n = 4: two
# redundant degrees of freedom).
#
# The paper gives no masses or inertias. The ones below are OUR CHOICE:
# rods of radius 1.5 cm with masses 0.5, 0.4, 0.3, 0.2 kg (lighter toward
# the tip, as the torque limits are), centre of mass at mid-link,
# Izz = m L²/12 + m r²/4, Ixx = m r²/2.
#
# Gravity: the arm moves in a HORIZONTAL plane. Gravity points along -z,
# parallel to every joint axis, so g(q) = 0.
# Velocity and position limits are also our choice (6 rad/s, ±170°).
name: paper_4link
kinematics: planar
task: planar_xy
gravity_mps2: [0.0, 0.0, -9.81]
joints:
  - name: joint1
    length_m: 0.2
    torque_limit_Nm: 5.0
    velocity_limit_radps: 6.0
    position_limits_rad: [-2.967, 2.967]
    link:
      mass_kg: 0.5
      com_m: [0.1, 0.0, 0.0]
      inertia_kgm2: [5.625e-5, 1.694792e-3, 1.694792e-3, 0.0, 0.0, 0.0]  # ixx, iyy, izz, ixy, ixz, iyz
  - name: joint2
    length_m: 0.2
    torque_limit_Nm: 4.0
    velocity_limit_radps: 6.0
    position_limits_rad: [-2.967, 2.967]
    link:
      mass_kg: 0.4
      com_m: [0.1, 0.0, 0.0]
      inertia_kgm2: [4.5e-5, 1.355833e-3, 1.355833e-3, 0.0, 0.0, 0.0]
  - name: joint3
    length_m: 0.2
    torque_limit_Nm: 3.0
    velocity_limit_radps: 6.0
    position_limits_rad: [-2.967, 2.967]
    link:
      mass_kg: 0.3
      com_m: [0.1, 0.0, 0.0]
      inertia_kgm2: [3.375e-5, 1.016875e-3, 1.016875e-3, 0.0, 0.0, 0.0]
  - name: joint4
    length_m: 0.2
    torque_limit_Nm: 2.0
    velocity_limit_radps: 6.0
    position_limits_rad: [-2.967, 2.967]
    link:
      mass_kg: 0.2
      com_m: [0.1, 0.0, 0.0]
      inertia_kgm2: [2.25e-5, 6.779167e-4, 6.779167e-4, 0.0, 0.0, 0.0]
