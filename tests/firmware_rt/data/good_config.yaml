# A complete, valid runtime config exercising every section.
robot:
  model: models/planar_2link.urdf
joint_bus_map:
  buses:
    - {name: sim0, backend: loopback}
  joints:
    - {joint: 1, bus: sim0, id: 1, protocol: mit}
    - {joint: 2, bus: sim0, id: 2, protocol: mit}
controller:
  stiffness:
    - [800.0, 100.0]
    - [100.0, 600.0]
  damping_ratio: 0.9
  nullspace:
    gain: 2.5
    damping_Nms_rad: 0.3
    axis_weights: [1.0, 0.5]
    joint_limit_zone_rad: 0.15
    joint_limit_frequency_Hz: 4.0
  torque_loop:
    k_tau: [0.5, 0.4]
    k_tau_dot_s: 0.002
    derivative_filter_hz: 150
limits:
  torque_rate_Nm_s: 800
  translational_stiffness_max_N_m: 2000
  rotational_stiffness_max_Nm_rad: 200
safety:
  stale_feedback_ticks: 3
  missed_deadline_burst: 20
  fault_action: zero_torque
  fault_damping_Nms_rad: 1.5
  fault_torque_fraction: 0.25
rt:
  policy: enforce
  priority: 90
  cpu: 1
  prefault_stack_bytes: 262144
  lock_memory: false
loop:
  rate_hz: 500
lcm:
  url: memq://
  channel_prefix: ARM1_
  joint_state_decimation: 2
  cartesian_state_decimation: 5
  timing_period_ticks: 250
  command_channel_enabled: true
  allow_without_telemetry: true
simulation:
  disturbance: {direction: [1, 0], force_N: 20}
