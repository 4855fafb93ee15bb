# The paper's 4-link arm against a simulated robot in ANOTHER process over
# two SocketCAN buses (vcan0, vcan1), at 100 Hz: a rate an emulated or
# loaded machine sustains (the kernel test guest in tests/kernel runs it
# under qemu without KVM, 5-10x slower than the host). Start the robot first,
# then the loop (docs/kernel-can.md):
#   stiffrt-sim --config config/sim/paper_4link_vcan.yaml --bus socketcan:vcan0 --bus socketcan:vcan1
#   stiffrt --config config/two_process_vcan.yaml --seconds 10 --summary-json run.json --record-can run.candump
# Gains for 100 Hz: with the 1 kHz set (1000 N/m, damping ratio 0.7,
# nullspace gain 20) joint 4, the lightest, runs away within 0.2 s of going
# active: its share of the Cartesian damping is too large for a long sample
# (plus one tick of transport delay). Less damping, not more, and a softer
# spring keep it. Measured over UDP on the host: at 250 Hz, 400 N/m with
# damping ratio 1.0 or 0.7 faults on joint 4's velocity limit, 0.4..0.5 runs;
# at 100 Hz, 400 N/m at 0.5 faults, 200 N/m at 0.3..0.5 runs. The loop's
# stability check (docs/configuration.md) puts the sampled loop's end at
# 105 N/m at the start pose at 100 Hz (200 N/m: 0.52 x), so 200 N/m is
# refused at start; 60 N/m holds with the margin 1.5. The nullspace gain
# falls with it: σ and its gradient grow as Kc falls (σ ~ 1/Kc), and at
# 100 Hz the optimiser's step (not modelled by the check) ran joint 4 away
# at 60 N/m with gain 5 (lockstep: 7 rad/s; gain 0.2: 1 rad/s, no fault).
robot:
  model: robots/paper_4link.yaml
joint_bus_map: sim/paper_4link_vcan_joints.yaml
controller:
  stiffness: [[60, 0], [0, 60]]     # N/m
  damping_ratio: 0.5
  disturbance_direction: [0, 1]
  nullspace:
    gain: 0.3
    damping_Nms_rad: 0.01
limits:
  torque_rate_Nm_s: 200
loop:
  rate_hz: 100
  activate_after_s: 0.5
safety:
  stale_feedback_ticks: 10    # the robot process gone for 0.1 s -> fault
  missed_deadline_burst: 50   # a shared, non-RT machine misses the odd deadline
  fault_damping_Nms_rad: 0.02
lcm:
  allow_without_telemetry: true
