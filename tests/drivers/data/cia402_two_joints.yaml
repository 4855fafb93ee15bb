# Two CiA 402 CST drives (nodes 1, 2) and one MIT drive on one bus; the MIT
# replies use host_id 0x10 because 0 is the CANopen NMT id.
tick_rate_hz: 1000
buses:
  - {name: arm, uri: "loopback:cia402_arm", bitrate_bps: 1000000, host_id: 16}
joints:
  - {name: hip, bus: arm, drive_id: 1, protocol: cia402, counts_per_rad: 10000, rated_torque_Nm: 20, max_torque_permille: 1500}
  - {name: knee, bus: arm, drive_id: 2, protocol: cia402, counts_per_rad: 4096, rated_torque_Nm: 10, direction: -1, gear_ratio: 2}
  - {name: wrist, bus: arm, drive_id: 3}
