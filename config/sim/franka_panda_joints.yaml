# Joint map of the simulated Franka Emika Panda: 7 MIT drives on 3 classical 1
# Mbit/s buses at 1 kHz (3 + 2 + 2 joints: three MIT drives take 750 of the 1000
# bit-times a bus has per tick with worst-case stuffing, the bus budget's 75 %
# line, which start-up checks). Joints 1-4 (87 N·m) are geared 5:1 (±90 N·m
# joint side from the ±18 N·m drive range), joints 5-7 (12 N·m) 1:1 (±18 N·m).
tick_rate_hz: 1000
stale_after_ticks: 3
buses:
  - {name: a, uri: "udp://127.0.0.1:22101?remote=127.0.0.1:22100", host_id: 0}
  - {name: b, uri: "udp://127.0.0.1:22103?remote=127.0.0.1:22102", host_id: 0}
  - {name: c, uri: "udp://127.0.0.1:22105?remote=127.0.0.1:22104", host_id: 0}
joints:
  - {name: j1, bus: a, drive_id: 1, gear_ratio: 5.0, ranges: {position_min_rad: -20, position_max_rad: 20}}
  - {name: j2, bus: a, drive_id: 2, gear_ratio: 5.0, ranges: {position_min_rad: -20, position_max_rad: 20}}
  - {name: j3, bus: a, drive_id: 3, gear_ratio: 5.0, ranges: {position_min_rad: -20, position_max_rad: 20}}
  - {name: j4, bus: b, drive_id: 1, gear_ratio: 5.0, ranges: {position_min_rad: -20, position_max_rad: 20}}
  - {name: j5, bus: b, drive_id: 2, gear_ratio: 1.0, ranges: {position_min_rad: -5, position_max_rad: 5}}
  - {name: j6, bus: c, drive_id: 1, gear_ratio: 1.0, ranges: {position_min_rad: -5, position_max_rad: 5}}
  - {name: j7, bus: c, drive_id: 2, gear_ratio: 1.0, ranges: {position_min_rad: -5, position_max_rad: 5}}
