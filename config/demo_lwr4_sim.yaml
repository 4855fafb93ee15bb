# The LWR demo of README.md and scripts/demo: the 7-DOF KUKA LWR 4-like arm holding a Cartesian
# stiffness at its flange, against the in-process simulated robot (sim_bus) on
# three loopback buses. From t = 2 s the environment pushes the flange down
# (a force along -z ramping to 20 N in 1 s). The controller is not told where
# the push comes from: it estimates the direction from the deviation x - x0
# (controller.disturbance_direction absent), and the nullspace optimisation
# (eq. 9-10) then turns the redundant elbow so the stiffness feasibility
# ellipsoid stretches along the push. In lockstep: σ along -z grows from
# about 113 to 131 mm and the predicted SFR margin (how much further the
# flange can be pushed before a joint saturates, gravity included) from
# about 115 to 155 mm, while the flange stays on the stiffness law
# (20 N / 1500 N/m = 13.3 mm).
#   stiffrt --config config/demo_lwr4_sim.yaml --seconds 20
#
# Why the gains are what they are: the model's wrist is very light (link 7:
# ~3e-4 kg·m² about its axis, and no rotor inertia), so at 1 kHz with one tick
# of bus latency any damping above ~0.1 N·m·s/rad on it is unstable. Hence the
# soft rotational stiffness (5 N·m/rad) and damping ratio (0.3), the small
# nullspace and fault damping, and hold damping scaled by each joint's
# effective inertia (safety.hold_damping_per_s).
robot:
  model: robots/kuka_lwr4.yaml
joint_bus_map: sim/kuka_lwr4_joints.yaml   # its URIs are not opened: the simulation section replaces the buses
controller:
  stiffness: [1500, 1500, 1500, 5, 5, 5]   # N/m, N·m/rad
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
    amplitude: 20.0     # N
    rate: 20.0          # N/s
    start_s: 2.0
