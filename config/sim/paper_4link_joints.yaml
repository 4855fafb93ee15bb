# Joint map of the simulated paper 4-link arm (Sec. V-A): four MIT drives on
# two classical 1 Mbit/s buses at 1 kHz (2 + 2 joints, 50 % load each).
# URIs are the controller's side; stiffrt-sim gets the mirrored ones via --bus.
tick_rate_hz: 1000
stale_after_ticks: 3
buses:
  - {name: a, uri: "udp://127.0.0.1:21001?remote=127.0.0.1:21000", bitrate_bps: 1000000, host_id: 0}
  - {name: b, uri: "udp://127.0.0.1:21003?remote=127.0.0.1:21002", bitrate_bps: 1000000, host_id: 0}
joints:
  - {name: joint1, bus: a, drive_id: 1}
  - {name: joint2, bus: a, drive_id: 2}
  - {name: joint3, bus: b, drive_id: 1}
  - {name: joint4, bus: b, drive_id: 2}
