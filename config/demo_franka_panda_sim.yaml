# Ready demo: the Franka Emika Panda (robots/franka_panda.yaml) holding a Cartesian
# stiffness at its gripper TCP against the in-process simulated robot on the
# buses of sim/franka_panda_joints.yaml. From t = 2 s the environment pushes the
# TCP along y (a force ramping to 20 N); the controller estimates the
# direction from x - x0 and the nullspace optimisation (eq. 9-10) turns the
# redundant joints so that sigma along the push grows.
#   stiffrt --config config/demo_franka_panda_sim.yaml --lockstep --seconds 20
# In lockstep: sigma along the push 77 -> 101 mm over the 20 s, no fault.
# The start pose is asymmetric: a pose mirror-symmetric about the xz plane is
# a stationary point of sigma along y and the nullspace would not move.
robot:
  model: robots/franka_panda.yaml
joint_bus_map: sim/franka_panda_joints.yaml   # its URIs are not opened: the simulation section replaces the buses
controller:
  stiffness: [1500, 1500, 1500, 20, 20, 20]   # N/m (N·m/rad)
  damping_ratio: 0.3
  nullspace:
    gain: 100.0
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
  model: robots/franka_panda.yaml
  joint_map: sim/franka_panda_joints.yaml
  rate_hz: 1000
  substeps: 10
  seed: 1
  initial_q: [-0.0785, 0.5096, -0.8587, -2.1293, 0.0157, 0.3700, -2.1852]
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
