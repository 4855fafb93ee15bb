# Joint map of the paper 4-link arm on two SocketCAN buses, vcan0 and vcan1
# (2 + 2 MIT drives), for config/two_process_vcan.yaml. On a robot PC replace
# vcan0/vcan1 by can0/can1 and set bitrate_bps to the buses' real bitrate.
# Make the virtual buses first (root):
#   modprobe vcan
#   ip link add dev vcan0 type vcan && ip link set vcan0 up
#   ip link add dev vcan1 type vcan && ip link set vcan1 up
tick_rate_hz: 100
stale_after_ticks: 3
buses:
  - {name: a, uri: "socketcan:vcan0", bitrate_bps: 1000000, host_id: 0}
  - {name: b, uri: "socketcan:vcan1", bitrate_bps: 1000000, host_id: 0}
joints:
  - {name: joint1, bus: a, drive_id: 1}
  - {name: joint2, bus: a, drive_id: 2}
  - {name: joint3, bus: b, drive_id: 1}
  - {name: joint4, bus: b, drive_id: 2}
