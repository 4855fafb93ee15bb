# The README's main demo: the 7-DOF KUKA LWR 4-like arm holding a Cartesian
# stiffness at its flange, against the in-process simulated robot (sim_bus) on
# three loopback buses. From t = 2 s the environment pushes the flange down
# (a force along -z that ramps to 40 N); the nullspace optimisation (eq. 9-10)
# turns the redundant joint so the stiffness feasibility ellipsoid stretches
# along the push: σ and the predicted SFR margin along -z grow while the
# flange stays on the stiffness law.
#   stiffrt --config config/demo_lwr4_sim.yaml --seconds 20
robot:
  model: robots/kuka_lwr4.yaml
joint_bus_map: sim/kuka_lwr4_joints.yaml   # its URIs are not opened: the simulation section replaces the buses
controller:
  stiffness: [1500, 1500, 1500, 150, 150, 150]   # N/m, N·m/rad
  damping_ratio: 0.7
  disturbance_direction: [0, 0, -1, 0, 0, 0]     # the push, task coordinates
  nullspace:
    gain: 200.0
    damping_Nms_rad: 2.0
limits:
  torque_rate_Nm_s: 2000
loop:
  rate_hz: 1000
  activate_after_s: 0.5
safety:
  stale_feedback_ticks: 5
  missed_deadline_burst: 50
  fault_action: damping_only
lcm:
  allow_without_telemetry: true
simulation:
  model: robots/kuka_lwr4.yaml
  joint_map: sim/kuka_lwr4_joints.yaml
  rate_hz: 1000
  substeps: 10
  seed: 1
  initial_q: [0.0, 0.5, 0.0, -1.2, 0.0, 0.6, 0.0]
  actuator: {time_constant_s: 0.0005}
  sensors: {torque_noise_Nm: 0.05, velocity_noise_rad_s: 0.0, encoder_counts_per_rev: 524288}
  friction: {enabled: true, coulomb_smoothing_rad_s: 0.001}
  drive: {watchdog_ticks: 20}
  environment:
    type: force
    direction: [0.0, 0.0, -1.0]
    profile: ramp
    amplitude: 40.0     # N
    rate: 10.0          # N/s
    start_s: 2.0
