# The OpenArm v1.0 right arm against a simulated robot in ANOTHER process
# over one CAN FD vcan, at 100 Hz (an emulated machine keeps that rate; the
# kernel test guest in tests/kernel runs it under qemu without KVM). Start the
# robot first, then the loop:
#   ip link add dev vcan0 type vcan && ip link set vcan0 mtu 72 up
#   stiffrt-sim --config config/sim/openarm_v1_vcan.yaml --bus 'socketcan:vcan0?fd=1&brs=1'
#   stiffrt --config config/two_process_openarm_vcan.yaml --seconds 10 --summary-json run.json --record-can run.candump
# The start-up verification reads the emulated motors' registers over the
# vcan before the loop starts. Gains for 100 Hz: softer than the 1 kHz demo;
# the loop's stability check (docs/configuration.md) holds 150 N/m, 2 N·m/rad
# only up to 0.99 x at the start pose at 100 Hz, so 90 N/m, 1.2 N·m/rad
# (the margin 1.5 and a little), and the nullspace gain down with it (σ grows
# as Kc falls, and so does the optimiser's step).
robot:
  model: robots/openarm_v1_right.yaml
joint_bus_map: sim/openarm_v1_vcan_joints.yaml
controller:
  stiffness: [90, 90, 90, 1.2, 1.2, 1.2]   # N/m (N·m/rad)
  damping_ratio: 0.3
  nullspace:
    gain: 0.5
    damping_Nms_rad: 0.01
limits:
  torque_rate_Nm_s: 200
  # The motors' rotor inertia at the joint (the simulator's estimates,
  # config/sim/openarm_v1_vcan.yaml): the hold damping and the stability
  # check of Kc both see it.
  drive_armature_kgm2: [0.02, 0.02, 0.01, 0.01, 0.005, 0.005, 0.005]
loop:
  rate_hz: 100
  activate_after_s: 0.5
safety:
  # The description's limits are the arm's mechanical stops (the vendor's
  # zero calibration drives joints into them at the same angles): a joint
  # resting on its stop, joint 4 at 0 with the elbow straight, reads a hair
  # past the limit. 0.03 rad (1.7 deg) of it is the stop, not a fault.
  position_limit_margin_rad: 0.03
  stale_feedback_ticks: 10
  missed_deadline_burst: 50
  fault_damping_Nms_rad: 0.02
lcm:
  allow_without_telemetry: true
