# /etc/stiffrt/robot.yaml — the site config that stiffrt.service runs.
#
# A starting point, not your robot: the paper's planar 2-link arm
# (|τ| ≤ 3, 2 N·m) on two MIT drives (ids 1 and 2) on can0 at 1 Mbit/s and
# 1 kHz. Replace the model, the joint map (drive ids, direction, zero offset,
# gear ratio, ranges of YOUR drives) and the gains before anything moves.
# Every key: /usr/share/doc/stiffrt/docs/configuration.md. Ready-made configs
# and robot models: /usr/share/stiffrt/config/.
#
# Paths are relative to this file; the one below reaches the packaged model
# from /etc/stiffrt/ (it also works in a tree unpacked with dpkg-deb -x).
# This file is a conffile: your edits survive upgrades.
robot:
  model: ../../usr/share/stiffrt/config/robots/paper_2link.yaml
joint_bus_map:
  tick_rate_hz: 1000
  stale_after_ticks: 3
  buses:
    - {name: a, uri: "socketcan:can0", bitrate_bps: 1000000, host_id: 0}
  joints:
    - {name: joint1, bus: a, drive_id: 1, protocol: mit}
    - {name: joint2, bus: a, drive_id: 2, protocol: mit}
controller:
  stiffness: [[1000, 200], [200, 2000]]   # N/m, the paper's Kc
  damping_ratio: 0.7
rt:
  policy: enforce        # refuse to run without SCHED_FIFO and locked memory
  priority: 80
loop:
  rate_hz: 1000
