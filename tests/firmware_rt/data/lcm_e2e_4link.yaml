# The ready 4-link config for the LCM end-to-end test, with two changes so that
# a loaded machine cannot keep the run from reaching active (where the
# CARTESIAN_STATE channel starts): activation after 0.1 s, and missed
# deadlines never fault (the test is about telemetry, not timing).
robot:
  model: ../../../config/robots/paper_4link.yaml
joint_bus_map: ../../../config/sim/paper_4link_joints.yaml
controller:
  stiffness: [[1000, 0], [0, 1000]]   # N/m
  damping_ratio: 0.7
  disturbance_direction: [0, 1]
  nullspace:
    gain: 100.0
    damping_Nms_rad: 0.3
limits:
  torque_rate_Nm_s: 200
loop:
  rate_hz: 1000
  activate_after_s: 0.1
safety:
  missed_deadline_burst: 100000
  # Light links (|I| ~ 1e-3 kg·m²): joint damping must stay far below I/T
  # (T = 1 ms, plus one tick of bus latency) or it destabilises the arm.
  fault_damping_Nms_rad: 0.02
lcm:
  allow_without_telemetry: true
simulation:
  model: ../../../config/robots/paper_4link.yaml
  joint_map: ../../../config/sim/paper_4link_joints.yaml
  rate_hz: 1000
  substeps: 10
  seed: 1
  initial_q: [0.3, 0.6, 0.6, 0.6]
  actuator: {time_constant_s: 0.0005}
  sensors: {torque_noise_Nm: 0.002, velocity_noise_rad_s: 0.0, encoder_counts_per_rev: 524288}
  end_stops: {stiffness_Nm_per_rad: 500.0, damping_Nm_s_per_rad: 2.0}
  friction: {enabled: true, coulomb_smoothing_rad_s: 0.001}
  drive: {watchdog_ticks: 20}
  environment:
    type: displacement
    direction: [0.0, 1.0, 0.0]
    profile: ramp
    amplitude: 0.01        # m
    rate: 0.005             # m/s
    start_s: 1.0
    stiffness_N_per_m: 2000.0
    damping_N_s_per_m: 5.0
