# Joint map of the simulated Kinova Gen3 7-DOF: 7 MIT drives on 3 classical 1
# Mbit/s buses at 1 kHz (3 + 2 + 2 joints: three MIT drives take 750 of the 1000
# bit-times a bus has per tick with worst-case stuffing, the bus budget's 75 %
# line, which start-up checks). Actuators 1-4 (39 N·m) are geared 3:1 (±54 N·m),
# 5-7 (9 N·m) 1:1 (±18 N·m). Joints 1, 3, 5, 7 are continuous: their position
# ranges span several turns (±20 rad joint side for 1/3, ±40 rad for 5/7).
# Velocity fields span ±20 rad/s (finer steps than the ±65 default on these 1:1
# joints).
tick_rate_hz: 1000
stale_after_ticks: 3
buses:
  - {name: a, uri: "udp://127.0.0.1:22141?remote=127.0.0.1:22140", host_id: 0}
  - {name: b, uri: "udp://127.0.0.1:22143?remote=127.0.0.1:22142", host_id: 0}
  - {name: c, uri: "udp://127.0.0.1:22145?remote=127.0.0.1:22144", host_id: 0}
joints:
  - {name: actuator_1, bus: a, drive_id: 1, gear_ratio: 3.0, ranges: {position_min_rad: -60, position_max_rad: 60, velocity_min_rad_s: -20, velocity_max_rad_s: 20}}
  - {name: actuator_2, bus: a, drive_id: 2, gear_ratio: 3.0, ranges: {position_min_rad: -10, position_max_rad: 10, velocity_min_rad_s: -20, velocity_max_rad_s: 20}}
  - {name: actuator_3, bus: a, drive_id: 3, gear_ratio: 3.0, ranges: {position_min_rad: -60, position_max_rad: 60, velocity_min_rad_s: -20, velocity_max_rad_s: 20}}
  - {name: actuator_4, bus: b, drive_id: 1, gear_ratio: 3.0, ranges: {position_min_rad: -10, position_max_rad: 10, velocity_min_rad_s: -20, velocity_max_rad_s: 20}}
  - {name: actuator_5, bus: b, drive_id: 2, gear_ratio: 1.0, ranges: {position_min_rad: -40, position_max_rad: 40, velocity_min_rad_s: -20, velocity_max_rad_s: 20}}
  - {name: actuator_6, bus: c, drive_id: 1, gear_ratio: 1.0, ranges: {position_min_rad: -5, position_max_rad: 5, velocity_min_rad_s: -20, velocity_max_rad_s: 20}}
  - {name: actuator_7, bus: c, drive_id: 2, gear_ratio: 1.0, ranges: {position_min_rad: -40, position_max_rad: 40, velocity_min_rad_s: -20, velocity_max_rad_s: 20}}
