# Ready demo: the Universal Robots UR5e (robots/ur5e.yaml) holding a Cartesian
# stiffness at its gripper TCP against the in-process simulated robot on the
# buses of sim/ur5e_joints.yaml. From t = 2 s the environment pushes the
# TCP along y (a force ramping to 20 N); the controller estimates the
# direction from x - x0 and the nullspace optimisation (eq. 9-10) turns the
# redundant joints so that sigma along the push grows.
#   stiffrt --config config/demo_ur5e_sim.yaml --lockstep --seconds 20
# In lockstep: sigma along the push 53 -> 143 mm over the 20 s, no fault.
# Six joints and a 3-D position task: three degrees of redundancy.
robot:
  model: robots/ur5e.yaml
joint_bus_map: sim/ur5e_joints.yaml   # its URIs are not opened: the simulation section replaces the buses
controller:
  stiffness: [2000, 2000, 2000]   # N/m (N·m/rad)
  damping_ratio: 0.3
  nullspace:
    gain: 10.0
    damping_Nms_rad: 0.05
limits:
  torque_rate_Nm_s: 2000
loop:
  rate_hz: 1000
  activate_after_s: 0.5
safety:
  stale_feedback_ticks: 5
  missed_deadline_burst: 50
  fault_action: damping_only
  fault_damping_Nms_rad: 0.1
  hold_damping_per_s: 100
lcm:
  allow_without_telemetry: true
simulation:
  model: robots/ur5e.yaml
  joint_map: sim/ur5e_joints.yaml
  rate_hz: 1000
  substeps: 10
  seed: 1
  initial_q: [0.0, -1.571, 1.571, -1.571, -1.571, 0.0]
  actuator: {time_constant_s: 0.0005}
  sensors: {torque_noise_Nm: 0.05, velocity_noise_rad_s: 0.0, encoder_counts_per_rev: 524288}
  friction: {enabled: true, coulomb_smoothing_rad_s: 0.001}
  drive: {watchdog_ticks: 20}
  environment:
    type: force
    direction: [0.0, 1.0, 0.0]
    profile: ramp
    amplitude: 20     # N
    rate: 20.0          # N/s
    start_s: 2.0
