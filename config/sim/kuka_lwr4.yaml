# A simulated KUKA LWR 4 (7 joints) with a constant 10 N push along −z on the
# tool from t = 2 s. Run:
#   stiffrt-sim --config config/sim/kuka_lwr4.yaml \
#     --bus "udp://127.0.0.1:22000?remote=127.0.0.1:22001" \
#     --bus "udp://127.0.0.1:22002?remote=127.0.0.1:22003" \
#     --bus "udp://127.0.0.1:22004?remote=127.0.0.1:22005"
model: ../robots/kuka_lwr4.urdf   # from branch core-io (needs stiffrt::core::load_robot_model)
joint_map: kuka_lwr4_joints.yaml
rate_hz: 1000
substeps: 10
seed: 1
initial_q: [0.0, 0.5, 0.0, -1.2, 0.0, 0.6, 0.0]
actuator: {time_constant_s: 0.0005}
sensors: {torque_noise_Nm: 0.05, velocity_noise_rad_s: 0.0, encoder_counts_per_rev: 524288}
end_stops: {stiffness_Nm_per_rad: 20000.0, damping_Nm_s_per_rad: 50.0}
friction: {enabled: true, coulomb_smoothing_rad_s: 0.001}
drive: {watchdog_ticks: 20}
environment:
  type: force
  direction: [0.0, 0.0, -1.0]
  profile: constant
  amplitude: 10.0     # N
  start_s: 2.0
faults: {}
