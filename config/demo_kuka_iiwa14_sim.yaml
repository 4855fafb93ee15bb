# Ready demo: the KUKA LBR iiwa 14 R820 (robots/kuka_iiwa14.yaml) holding a Cartesian
# stiffness at its gripper TCP against the in-process simulated robot on the
# buses of sim/kuka_iiwa14_joints.yaml. From t = 2 s the environment pushes the
# TCP along y (a force ramping to 30 N); the controller estimates the
# direction from x - x0 and the nullspace optimisation (eq. 9-10) turns the
# redundant joints so that sigma along the push grows.
#   stiffrt --config config/demo_kuka_iiwa14_sim.yaml --lockstep --seconds 20
# In lockstep: sigma along the push 56 -> 87 mm over the 20 s, no fault.
# The start pose is that of config/paper_coman_like.yaml, asymmetric on
# purpose. The rotational stiffness is soft: the simulated arm has no rotor
# inertia (no simulation.actuator.armature_kgm2), and with 300 N·m/rad (the
# paper's) joint 7 overspeeds within 40 ms. The paper's LWR experiment at
# 300 N·m/rad is config/paper_lwr4_experiment_sim.yaml.
robot:
  model: robots/kuka_iiwa14.yaml
joint_bus_map: sim/kuka_iiwa14_joints.yaml   # its URIs are not opened: the simulation section replaces the buses
controller:
  stiffness: [3000, 3000, 3000, 5, 5, 5]   # N/m (N·m/rad)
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
  model: robots/kuka_iiwa14.yaml
  joint_map: sim/kuka_iiwa14_joints.yaml
  rate_hz: 1000
  substeps: 10
  seed: 1
  initial_q: [0.7854, 0.5236, -0.7854, -1.5708, -0.5236, 0.7854, 0.3491]
  actuator: {time_constant_s: 0.0005}
  sensors: {torque_noise_Nm: 0.05, velocity_noise_rad_s: 0.0, encoder_counts_per_rev: 524288}
  friction: {enabled: true, coulomb_smoothing_rad_s: 0.001}
  drive: {watchdog_ticks: 20}
  environment:
    type: force
    direction: [0.0, 1.0, 0.0]
    profile: ramp
    amplitude: 30     # N
    rate: 20.0          # N/s
    start_s: 2.0
