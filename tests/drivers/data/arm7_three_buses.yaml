# 7 MIT joints on three classical 1 Mbit/s buses at 1 kHz (3 + 2 + 2 joints).
tick_rate_hz: 1000
stale_after_ticks: 3
buses:
  - {name: a, uri: "loopback:arm7_a", bitrate_bps: 1000000, host_id: 0}
  - {name: b, uri: "loopback:arm7_b", bitrate_bps: 1000000, host_id: 0}
  - {name: c, uri: "loopback:arm7_c", bitrate_bps: 1000000, host_id: 0}
joints:
  - {name: shoulder_pan, bus: a, drive_id: 1, gear_ratio: 1.0}
  - {name: shoulder_lift, bus: a, drive_id: 2, direction: -1}
  - {name: upper_arm_roll, bus: a, drive_id: 3, zero_offset_rad: 0.25}
  - {name: elbow, bus: b, drive_id: 1, reply_len: 8,
     ranges: {velocity_min_rad_s: -50, velocity_max_rad_s: 50, torque_min_Nm: -25, torque_max_Nm: 25,
              temperature_offset_C: -40}}
  - {name: forearm_roll, bus: b, drive_id: 2}
  - {name: wrist_pitch, bus: c, drive_id: 1, gear_ratio: 2.0}
  - {name: wrist_roll, bus: c, drive_id: 2, direction: -1, gear_ratio: 2.0, zero_offset_rad: -1.0}
