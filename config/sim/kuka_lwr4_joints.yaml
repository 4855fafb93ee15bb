# Joint map of the simulated KUKA LWR 4: seven MIT drives on three classical
# 1 Mbit/s buses at 1 kHz (3 + 2 + 2 joints). Joints 1-5 are geared 10:1
# (±180 N·m joint side from the ±18 N·m drive range), joints 6-7 2:1 (±36 N·m);
# the position range is widened to cover the joint range through the gear.
tick_rate_hz: 1000
stale_after_ticks: 3
buses:
  - {name: a, uri: "udp://127.0.0.1:22001?remote=127.0.0.1:22000", host_id: 0}
  - {name: b, uri: "udp://127.0.0.1:22003?remote=127.0.0.1:22002", host_id: 0}
  - {name: c, uri: "udp://127.0.0.1:22005?remote=127.0.0.1:22004", host_id: 0}
joints:
  - {name: a1, bus: a, drive_id: 1, gear_ratio: 10.0, ranges: {position_min_rad: -40, position_max_rad: 40}}
  - {name: a2, bus: a, drive_id: 2, gear_ratio: 10.0, ranges: {position_min_rad: -40, position_max_rad: 40}}
  - {name: a3, bus: a, drive_id: 3, gear_ratio: 10.0, ranges: {position_min_rad: -40, position_max_rad: 40}}
  - {name: a4, bus: b, drive_id: 1, gear_ratio: 10.0, ranges: {position_min_rad: -40, position_max_rad: 40}}
  - {name: a5, bus: b, drive_id: 2, gear_ratio: 10.0, ranges: {position_min_rad: -40, position_max_rad: 40}}
  - {name: a6, bus: c, drive_id: 1, gear_ratio: 2.0, ranges: {position_min_rad: -25, position_max_rad: 25}}
  - {name: a7, bus: c, drive_id: 2, gear_ratio: 2.0, ranges: {position_min_rad: -25, position_max_rad: 25}}
