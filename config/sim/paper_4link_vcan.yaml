# The paper's planar 4-link arm (config/sim/paper_4link.yaml) for the
# two-process setup over vcan0/vcan1 at 100 Hz (config/two_process_vcan.yaml):
# the same robot and environment, its physics at 100 Hz x 20 substeps so that
# an emulated or loaded machine keeps simulated time with wall time. Run:
#   stiffrt-sim --config config/sim/paper_4link_vcan.yaml --bus socketcan:vcan0 --bus socketcan:vcan1
model: ../robots/paper_4link.yaml   # from branch core-io; builtin:paper_4link works without a loader
joint_map: paper_4link_vcan_joints.yaml
rate_hz: 100            # the loop's rate in config/two_process_vcan.yaml
substeps: 20            # 2 kHz integration: light enough for an emulated machine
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
  amplitude: 0.05        # m
  rate: 0.025            # m/s
  start_s: 1.0
  stiffness_N_per_m: 2000.0
  damping_N_s_per_m: 5.0
faults: {}
