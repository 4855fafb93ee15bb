# Joint map of the simulated OpenArm v1.0 right arm (robots/openarm_v1_right.yaml):
# the arm's 7 Damiao DM-J motors on one CAN FD bus (1 Mbit/s arbitration,
# 5 Mbit/s data with bit-rate switching), MIT mode, the vendor's ids: ESC ids
# 0x01-0x07 (commands), master ids 0x11-0x17 (replies). The gripper motor
# (DM4310, 0x08 / 0x18) is left out: the model carries the hand as a rigid
# load at a fixed opening, so its motor must not be driven by this loop.
# Bus budget at 1 kHz: 7 x (55.8 + 55.8) = 781.2 of 1000 bit-times (78 %,
# over the 75 % line: a warning); classical CAN would need 1890 (refused).
tick_rate_hz: 1000
stale_after_ticks: 3
buses:
  - {name: can0, uri: "loopback:openarm", bitrate_bps: 1000000, data_bitrate_bps: 5000000}
joints:
  - {name: joint1, bus: can0, protocol: damiao, motor: DM8009, drive_id: 0x01, reply_id: 0x11, max_temperature_C: 75}
  - {name: joint2, bus: can0, protocol: damiao, motor: DM8009, drive_id: 0x02, reply_id: 0x12, max_temperature_C: 75}
  - {name: joint3, bus: can0, protocol: damiao, motor: DM4340, drive_id: 0x03, reply_id: 0x13, max_temperature_C: 75}
  - {name: joint4, bus: can0, protocol: damiao, motor: DM4340, drive_id: 0x04, reply_id: 0x14, max_temperature_C: 75}
  - {name: joint5, bus: can0, protocol: damiao, motor: DM4310, drive_id: 0x05, reply_id: 0x15, max_temperature_C: 75}
  - {name: joint6, bus: can0, protocol: damiao, motor: DM4310, drive_id: 0x06, reply_id: 0x16, max_temperature_C: 75}
  - {name: joint7, bus: can0, protocol: damiao, motor: DM4310, drive_id: 0x07, reply_id: 0x17, max_temperature_C: 75}
