# The paper's 4-link arm (config/demo_4link_sim.yaml) against a simulated
# robot in ANOTHER process, over the UDP bus (cannelloni format) on loopback,
# in real time — the same way the loop talks to drives on can0. Start the
# robot first, then the loop (docs/simulation.md, "Two processes"):
#   stiffrt-sim --config config/sim/paper_4link.yaml \
#     --bus "udp://127.0.0.1:21000?remote=127.0.0.1:21001" \
#     --bus "udp://127.0.0.1:21002?remote=127.0.0.1:21003"
#   stiffrt --config config/two_process_4link.yaml --seconds 10 --summary-json run.json --record-can run.candump
# The joint map's URIs are the loop's side of those two buses. For vcan0 or
# can0 point joint_bus_map at a map with socketcan: URIs instead.
robot:
  model: robots/paper_4link.yaml
joint_bus_map: sim/paper_4link_joints.yaml
controller:
  stiffness: [[1000, 0], [0, 1000]]   # N/m
  damping_ratio: 0.7
  disturbance_direction: [0, 1]
  nullspace:
    gain: 20.0
    damping_Nms_rad: 0.01
limits:
  torque_rate_Nm_s: 200
loop:
  rate_hz: 1000
  activate_after_s: 0.5
safety:
  stale_feedback_ticks: 5     # the robot process gone for 5 ticks → fault
  missed_deadline_burst: 50   # a shared, non-RT machine misses the odd deadline
  fault_damping_Nms_rad: 0.02
lcm:
  allow_without_telemetry: true
