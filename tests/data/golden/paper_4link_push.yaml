# golden-seconds: 1.5
# golden-stop-tick: 1500   (golden-seconds · loop.rate_hz: the tick the recorded run was told to stop; ctest passes it as --stop-tick)
# Golden session: the paper's 4-link arm (config/demo_4link_sim.yaml, shortened)
# against the in-process simulated robot; active from 0.3 s, the environment
# pushes the tool point along +y from 0.5 s (spring anchor ramp, 2 cm/s).
# Regenerate with scripts/regenerate-golden-logs (see there when).
robot:
  model: ../../../config/robots/paper_4link.yaml
joint_bus_map: ../../../config/sim/paper_4link_joints.yaml
controller:
  stiffness: [[1000, 0], [0, 1000]]
  damping_ratio: 0.7
  disturbance_direction: [0, 1]
  nullspace: {gain: 20.0, damping_Nms_rad: 0.01}
limits: {torque_rate_Nm_s: 200}
loop: {rate_hz: 1000, activate_after_s: 0.3}
safety: {fault_damping_Nms_rad: 0.02}
lcm: {url: "memq://", allow_without_telemetry: true}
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
    amplitude: 0.02
    rate: 0.02
    start_s: 0.5
    stiffness_N_per_m: 2000.0
    damping_N_s_per_m: 5.0
