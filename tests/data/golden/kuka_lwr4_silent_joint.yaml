# golden-seconds: 1.6
# golden-stop-tick: 1600   (golden-seconds · loop.rate_hz: the tick the recorded run was told to stop; ctest passes it as --stop-tick)
# Golden session: the LWR 4 push of kuka_lwr4_push.yaml, and joint 4 falls
# silent at tick 700 (its drive stops answering): the loop must fault within
# safety.stale_feedback_ticks (5) ticks, hold the damping-only torque, then disable.
# Regenerate with scripts/regenerate-golden-logs (see there when).
robot:
  model: ../../../config/robots/kuka_lwr4.yaml
joint_bus_map: ../../../config/sim/kuka_lwr4_joints.yaml
controller:
  stiffness: [1500, 1500, 1500, 5, 5, 5]
  damping_ratio: 0.3
  disturbance_direction: [0, 0, -1, 0, 0, 0]
  nullspace: {gain: 10.0, damping_Nms_rad: 0.05}
limits: {torque_rate_Nm_s: 2000}
loop: {rate_hz: 1000, activate_after_s: 0.3}
safety: {stale_feedback_ticks: 5, missed_deadline_burst: 50, fault_action: damping_only, fault_damping_Nms_rad: 0.1, hold_damping_per_s: 100}
lcm: {url: "memq://", allow_without_telemetry: true}
simulation:
  model: ../../../config/robots/kuka_lwr4.yaml
  joint_map: ../../../config/sim/kuka_lwr4_joints.yaml
  rate_hz: 1000
  substeps: 10
  seed: 1
  initial_q: [0.0, 0.5, 0.0, -1.2, 0.0, 0.6, 0.0]
  actuator: {time_constant_s: 0.0005}
  sensors: {torque_noise_Nm: 0.05, velocity_noise_rad_s: 0.0, encoder_counts_per_rev: 524288}
  friction: {enabled: true, coulomb_smoothing_rad_s: 0.001}
  drive: {watchdog_ticks: 20}
  environment:
    type: force
    direction: [0.0, 0.0, -1.0]
    profile: ramp
    amplitude: 20.0
    rate: 40.0
    start_s: 0.5
  faults:
    silent: {joint: 4, start_tick: 700, duration_ticks: 0}
