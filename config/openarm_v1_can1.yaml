# OpenArm v1.0, the left arm on its real bus: one CAN FD bus (can1, 1 Mbit/s
# arbitration, 5 Mbit/s data with bit-rate switching), its seven Damiao DM-J
# motors in MIT mode with the vendor's ids (ESC 0x01-0x07 take commands,
# master ids 0x11-0x17 reply), 1 kHz. The other arm is a second process on
# can0 (openarm_v1_can0.yaml, the right arm).
#
# Before the first start (docs/openarm.md):
#   sudo ip link set can1 up type can bitrate 1000000 dbitrate 5000000 fd on restart-ms 100
#   stiffrt-can probe --config /usr/share/stiffrt/config/openarm_v1_can1.yaml   # read-only, must say "no problems found"
#   stiffrt --config openarm_v1_can1.yaml --summary-json run.json --record-can run.candump
# or, installed: sudo systemctl start stiffrt-openarm@can1
# At start-up the runtime reads CTRL_MODE, PMAX, VMAX, TMAX, ESC_ID and
# MST_ID from every motor and refuses to run when one differs from this map.
#
# The gripper motor (DM4310, ESC 0x08 / master 0x18) is left out: the model
# carries the hand as a rigid load with its fingers closed, and this loop
# must not drive a joint the model does not have. It stays disabled.
# Zero: the joint zero is the motors' zero as the vendor's zero-position
# calibration stores it (direction +1, no offset here); check each joint's
# sign against the model with the arm held before you let it go.
# Safety: the model's joint torque limits are the description's efforts
# (40, 40, 27, 27, 7, 7, 7 N·m), inside the motors' TMAX (54, 54, 28, 28, 10,
# 10, 10 N·m); the torque limiter and the torque-rate limit apply before the
# MIT packing; replies above 70 °C (MOS or rotor) fault the loop, as does any
# Damiao fault status or a motor that drops out of "enabled".
robot:
  model: robots/openarm_v1_left.yaml
joint_bus_map:
  tick_rate_hz: 1000
  stale_after_ticks: 3
  buses:
    - {name: can1, uri: "socketcan:can1?fd=1&brs=1", bitrate_bps: 1000000, data_bitrate_bps: 5000000}
  joints:
    - {name: joint1, bus: can1, protocol: damiao, motor: DM8009, drive_id: 0x01, reply_id: 0x11, max_temperature_C: 70}
    - {name: joint2, bus: can1, protocol: damiao, motor: DM8009, drive_id: 0x02, reply_id: 0x12, max_temperature_C: 70}
    - {name: joint3, bus: can1, protocol: damiao, motor: DM4340, drive_id: 0x03, reply_id: 0x13, max_temperature_C: 70}
    - {name: joint4, bus: can1, protocol: damiao, motor: DM4340, drive_id: 0x04, reply_id: 0x14, max_temperature_C: 70}
    - {name: joint5, bus: can1, protocol: damiao, motor: DM4310, drive_id: 0x05, reply_id: 0x15, max_temperature_C: 70}
    - {name: joint6, bus: can1, protocol: damiao, motor: DM4310, drive_id: 0x06, reply_id: 0x16, max_temperature_C: 70}
    - {name: joint7, bus: can1, protocol: damiao, motor: DM4310, drive_id: 0x07, reply_id: 0x17, max_temperature_C: 70}
controller:
  stiffness: [300, 300, 300, 5, 5, 5]   # N/m (N·m/rad): what the wrists hold, docs/openarm.md
  damping_ratio: 0.3
  nullspace:
    gain: 5.0
    damping_Nms_rad: 0.02
limits:
  torque_rate_Nm_s: 500
  translational_stiffness_max_N_m: 1000
  rotational_stiffness_max_Nm_rad: 20
rt:
  policy: enforce
  priority: 80
loop:
  rate_hz: 1000
  activate_after_s: 1.0
safety:
  # The description's limits are the arm's mechanical stops (the vendor's
  # zero calibration drives joints into them at the same angles): a joint
  # resting on its stop, joint 4 at 0 with the elbow straight, reads a hair
  # past the limit. 0.03 rad (1.7 deg) of it is the stop, not a fault.
  position_limit_margin_rad: 0.03
  stale_feedback_ticks: 5
  missed_deadline_burst: 10
  fault_action: damping_only
  fault_damping_Nms_rad: 0.05
  connect_timeout_s: 2.0
  shutdown_ramp_s: 0.3
lcm:
  channel_prefix: STIFFRT_LEFT_
