# The simulated OpenArm v1.0 right arm for stiffrt-sim (another process than
# the loop): its seven Damiao motors on the joint map's one CAN FD bus,
# answering the loop, the start-up verification and `stiffrt-can probe`.
#   stiffrt-sim --config config/sim/openarm_v1.yaml --bus 'socketcan:vcan0?fd=1&brs=1'
#   stiffrt-can probe --config config/sim/openarm_v1_vcan_joints.yaml
# The same robot as config/demo_openarm_sim.yaml's simulation section, with
# no push. drive.damiao may set a motor up differently from the joint map
# (another motor type, other ids, another control mode, silent, classical
# replies) to see what the probe and the start-up verification say.
model: ../robots/openarm_v1_right.yaml
joint_map: openarm_v1_joints.yaml
rate_hz: 1000
substeps: 10
seed: 1
initial_q: [0.5236, 0.1745, -0.5236, 1.0472, 0.6981, -0.3491, 0.5236]
actuator: {time_constant_s: 0.0005}
sensors: {torque_noise_Nm: 0.01, velocity_noise_rad_s: 0.0, encoder_counts_per_rev: 524288}
friction: {enabled: true, coulomb_smoothing_rad_s: 0.001}
drive: {watchdog_ticks: 20}
