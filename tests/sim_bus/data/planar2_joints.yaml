# The paper's 2-link arm: two MIT drives on one bus.
tick_rate_hz: 1000
buses:
  - {name: a, uri: "loopback:planar2", host_id: 0}
joints:
  - {name: joint1, bus: a, drive_id: 1}
  - {name: joint2, bus: a, drive_id: 2, direction: -1, gear_ratio: 2.0}
