# Joint map of the simulated Universal Robots UR5e: 6 MIT drives on 2 classical
# 1 Mbit/s buses at 1 kHz (3 + 3 joints: three MIT drives take 750 of the 1000
# bit-times a bus has per tick with worst-case stuffing, the bus budget's 75 %
# line, which start-up checks). The 150 N·m joints are geared 10:1 (±180 N·m),
# the 28 N·m wrists 2:1 (±36 N·m); the ±2π joint ranges fit the position fields.
tick_rate_hz: 1000
stale_after_ticks: 3
buses:
  - {name: a, uri: "udp://127.0.0.1:22161?remote=127.0.0.1:22160", host_id: 0}
  - {name: b, uri: "udp://127.0.0.1:22163?remote=127.0.0.1:22162", host_id: 0}
joints:
  - {name: shoulder_pan, bus: a, drive_id: 1, gear_ratio: 10.0, ranges: {position_min_rad: -70, position_max_rad: 70}}
  - {name: shoulder_lift, bus: a, drive_id: 2, gear_ratio: 10.0, ranges: {position_min_rad: -70, position_max_rad: 70}}
  - {name: elbow, bus: a, drive_id: 3, gear_ratio: 10.0, ranges: {position_min_rad: -70, position_max_rad: 70}}
  - {name: wrist_1, bus: b, drive_id: 1, gear_ratio: 2.0, ranges: {position_min_rad: -15, position_max_rad: 15}}
  - {name: wrist_2, bus: b, drive_id: 2, gear_ratio: 2.0, ranges: {position_min_rad: -15, position_max_rad: 15}}
  - {name: wrist_3, bus: b, drive_id: 3, gear_ratio: 2.0, ranges: {position_min_rad: -15, position_max_rad: 15}}
