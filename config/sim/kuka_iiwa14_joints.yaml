# Joint map of the simulated KUKA LBR iiwa 14 R820: 7 MIT drives on 3 classical
# 1 Mbit/s buses at 1 kHz (3 + 2 + 2 joints: three MIT drives take 750 of the
# 1000 bit-times a bus has per tick with worst-case stuffing, the bus budget's
# 75 % line, which start-up checks). A1-A2 (320 N·m) are geared 20:1 (±360 N·m),
# A3-A5 (176/110 N·m) 10:1 (±180 N·m), A6-A7 (40 N·m) 3:1 (±54 N·m).
tick_rate_hz: 1000
stale_after_ticks: 3
buses:
  - {name: a, uri: "udp://127.0.0.1:22121?remote=127.0.0.1:22120", host_id: 0}
  - {name: b, uri: "udp://127.0.0.1:22123?remote=127.0.0.1:22122", host_id: 0}
  - {name: c, uri: "udp://127.0.0.1:22125?remote=127.0.0.1:22124", host_id: 0}
joints:
  - {name: a1, bus: a, drive_id: 1, gear_ratio: 20.0, ranges: {position_min_rad: -70, position_max_rad: 70}}
  - {name: a2, bus: a, drive_id: 2, gear_ratio: 20.0, ranges: {position_min_rad: -50, position_max_rad: 50}}
  - {name: a3, bus: a, drive_id: 3, gear_ratio: 10.0, ranges: {position_min_rad: -35, position_max_rad: 35}}
  - {name: a4, bus: b, drive_id: 1, gear_ratio: 10.0, ranges: {position_min_rad: -30, position_max_rad: 30}}
  - {name: a5, bus: b, drive_id: 2, gear_ratio: 10.0, ranges: {position_min_rad: -35, position_max_rad: 35}}
  - {name: a6, bus: c, drive_id: 1, gear_ratio: 3.0, ranges: {position_min_rad: -8, position_max_rad: 8}}
  - {name: a7, bus: c, drive_id: 2, gear_ratio: 3.0, ranges: {position_min_rad: -10, position_max_rad: 10}}
