# The paper's KUKA LWR experiment (Sec. V-C, Fig. 11) in lockstep: the 7-DOF
# KUKA LWR 4-like arm (robots/kuka_lwr4.yaml, 6-D pose of the flange: one
# degree of redundancy) holds the paper's diagonal stiffness, 3 kN/m and
# 0.3 kN·m/rad, against the in-process simulated robot on three loopback
# buses. From t = 2 s the environment pushes the flange along +y (a force
# ramping at 20 N/s to 30 N, i.e. 10 mm on the stiffness law). The
# controller estimates the direction from x - x0, and the nullspace
# optimisation (eq. 9-10) turns the arm so that sigma along the push grows.
#   stiffrt --config config/paper_lwr4_experiment_sim.yaml --lockstep --seconds 20 --trajectory-csv lwr.csv
# In lockstep: no fault, sigma along y about 64 -> 122 mm; the q trajectory
# behind docs/figures/fig11_sfp_trajectory.svg (scripts/paper-figures).
#
# The start pose is OUR CHOICE (the paper gives no joint angles): picked from
# random poses by `stiffrt-analyze optimize` with this Kc (large sigma gain,
# final pose well inside the joint ranges), asymmetric on purpose (a pose
# mirror-symmetric about the xz plane is a stationary point of sigma along y).
#
# Why the simulated drives have armature (simulation.actuator.armature_kgm2):
# a drive's rotor turns N times faster than its joint (N the gear ratio), so
# its inertia appears at the joint as N² · J_rotor, on the diagonal of M. The
# link model (kuka_lwr4.urdf) has none, and without it the wrist is very light
# (link 7 + flange: 3.2e-4 kg·m² about axis 7): 300 N·m/rad on it is a mode
# near sqrt(300 / 3.2e-4) ≈ 970 rad/s, i.e. ω·T ≈ 1 at the 1 kHz tick with
# one tick of bus latency. Measured in lockstep, without armature this
# config faults on a joint-7 overspeed within 5-15 ms of activation whatever
# the damping ratio (0, 0.1, 0.3, 0.7, 1.0), the substeps (10, 100) or the
# actuator lag (0 or 0.5 ms), and even at 30 N·m/rad; with 0.003 kg·m² on
# every joint it runs fault-free.
# The values below are ESTIMATES, not published figures (KUKA publishes no
# per-joint rotor inertia for the LWR 4): the LWR's joints drive Harmonic
# Drive gears of ratio of order 100 with brushless motors of three sizes
# (large at the shoulder, small at the wrist), and rotor inertias of order
# 1e-6 to 1e-5 kg·m² reflect to 0.01 to 1 kg·m². We take the low end, falling
# from shoulder to wrist, 10x above the 0.003 kg·m² that is already stable.
# The controller's model has no armature (KUKA's interface gives the link
# inertia matrix too); it sees the armature as an unmodelled inertia.
robot:
  model: robots/kuka_lwr4.yaml
joint_bus_map: sim/kuka_lwr4_joints.yaml   # its URIs are not opened: the simulation section replaces the buses
controller:
  stiffness: [3000, 3000, 3000, 300, 300, 300]   # N/m, N·m/rad: the paper's Kc
  damping_ratio: 0.3
  nullspace:
    gain: 30.0      # 100 trips joint 1's 110 deg/s speed limit at t = 3.9 s
    damping_Nms_rad: 0.05
limits:
  torque_rate_Nm_s: 2000
  # The simulated drives' armature (below): the stability check of Kc adds it
  # to M(q); without it the light wrist cannot hold 300 N·m/rad at 1 kHz.
  drive_armature_kgm2: [0.2, 0.2, 0.1, 0.1, 0.05, 0.03, 0.03]
loop:
  rate_hz: 1000
  activate_after_s: 0.5
safety:
  stale_feedback_ticks: 5
  missed_deadline_burst: 50
  fault_action: damping_only
  fault_damping_Nms_rad: 0.1
  hold_damping_per_s: 100
lcm:
  allow_without_telemetry: true
simulation:
  model: robots/kuka_lwr4.yaml
  joint_map: sim/kuka_lwr4_joints.yaml
  rate_hz: 1000
  substeps: 10
  seed: 1
  # (-61.7, -13.3, 22.5, -42.9, -93.3, 53.0, -38.0) deg
  initial_q: [-1.0769, -0.2321, 0.3927, -0.7487, -1.6284, 0.9250, -0.6632]
  actuator:
    time_constant_s: 0.0005
    armature_kgm2: [0.2, 0.2, 0.1, 0.1, 0.05, 0.03, 0.03]   # estimates, see above
  sensors: {torque_noise_Nm: 0.05, velocity_noise_rad_s: 0.0, encoder_counts_per_rev: 524288}
  friction: {enabled: true, coulomb_smoothing_rad_s: 0.001}
  drive: {watchdog_ticks: 20}
  environment:
    type: force
    direction: [0.0, 1.0, 0.0]
    profile: ramp
    amplitude: 30.0     # N
    rate: 20.0          # N/s
    start_s: 2.0
