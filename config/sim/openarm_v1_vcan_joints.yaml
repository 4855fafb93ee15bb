# The OpenArm joint map (openarm_v1_joints.yaml) on an FD vcan, for the loop
# or `stiffrt-can probe` in one process and stiffrt-sim (sim/openarm_v1.yaml)
# in another (docs/openarm.md, tests/kernel):
#   ip link add dev vcan0 type vcan && ip link set vcan0 mtu 72 up
# At 100 Hz (config/two_process_openarm_vcan.yaml): a rate an emulated
# machine keeps (the kernel test guest runs qemu without KVM).
tick_rate_hz: 100
stale_after_ticks: 3
buses:
  - {name: can0, uri: "socketcan:vcan0?fd=1&brs=1", bitrate_bps: 1000000, data_bitrate_bps: 5000000}
joints:
  - {name: joint1, bus: can0, protocol: damiao, motor: DM8009, drive_id: 0x01, reply_id: 0x11, max_temperature_C: 75}
  - {name: joint2, bus: can0, protocol: damiao, motor: DM8009, drive_id: 0x02, reply_id: 0x12, max_temperature_C: 75}
  - {name: joint3, bus: can0, protocol: damiao, motor: DM4340, drive_id: 0x03, reply_id: 0x13, max_temperature_C: 75}
  - {name: joint4, bus: can0, protocol: damiao, motor: DM4340, drive_id: 0x04, reply_id: 0x14, max_temperature_C: 75}
  - {name: joint5, bus: can0, protocol: damiao, motor: DM4310, drive_id: 0x05, reply_id: 0x15, max_temperature_C: 75}
  - {name: joint6, bus: can0, protocol: damiao, motor: DM4310, drive_id: 0x06, reply_id: 0x16, max_temperature_C: 75}
  - {name: joint7, bus: can0, protocol: damiao, motor: DM4310, drive_id: 0x07, reply_id: 0x17, max_temperature_C: 75}
