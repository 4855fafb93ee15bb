# The simulated OpenArm v1.0 right arm for stiffrt-sim at 100 Hz over an FD
# vcan (config/two_process_openarm_vcan.yaml is the loop; tests/kernel runs
# both in the qemu guest):
#   stiffrt-sim --config config/sim/openarm_v1_vcan.yaml --bus 'socketcan:vcan0?fd=1&brs=1'
# The loop runs at 100 Hz; the simulated motors at 1 kHz (x 2 substeps), so
# that, like a real Damiao motor, each answers a command within a
# millisecond, not a whole loop tick later: at 100 Hz the answer to the
# command of tick k reached the loop only at tick k + 2, and the hold
# damping rang on that delay. A push along +y ramping to 5 N from 1 s after
# the motors are enabled.
model: ../robots/openarm_v1_right.yaml
joint_map: openarm_v1_vcan_joints.yaml
rate_hz: 1000
substeps: 2
seed: 1
initial_q: [0.5236, 0.1745, -0.5236, 1.0472, 0.6981, -0.3491, 0.5236]
# The arm is held at initial_q (a stand, an operator's hand) until the
# runtime enables the first motor, as a real arm is started. Free, the
# unpowered arm falls onto its end stops in the second the runtime takes to
# start and verify its motors, and a joint on its stop (joint 3 at 1.589 rad,
# joint 6 at 0.802 rad) reads past its limit: the runtime faults at once.
supported_until_enabled: true
# Armature: the motors' rotor inertia seen at the joint, not published; these
# are estimates of its order (DM8009 / DM4340 / DM4310 rotors through their
# gearboxes). They and the soft end stops keep a 2 kHz integration stable
# while the arm hangs unpowered (start-up verification, enabling): the
# wrist links' own inertia (1e-4 kg m^2) against the default 1e4 N m/rad
# stop diverges at that step.
actuator: {time_constant_s: 0.0005, armature_kgm2: [0.02, 0.02, 0.01, 0.01, 0.005, 0.005, 0.005]}
end_stops: {stiffness_Nm_per_rad: 100.0, damping_Nm_s_per_rad: 0.5}
sensors: {torque_noise_Nm: 0.01, velocity_noise_rad_s: 0.0, encoder_counts_per_rev: 524288}
friction: {enabled: true, coulomb_smoothing_rad_s: 0.001}
drive: {watchdog_ticks: 200}   # 0.2 s: 20 loop ticks without a command
environment:
  type: force
  direction: [0.0, 1.0, 0.0]
  profile: ramp
  amplitude: 5
  rate: 5.0
  start_s: 1.0
