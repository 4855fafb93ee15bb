# Ready demo: OpenArm v1.0, the right arm (robots/openarm_v1_right.yaml), on
# its real protocol: the in-process simulated robot emulates the arm's seven
# Damiao DM-J motors (status nibble, MOS and rotor temperatures, the 0x7FF
# registers) on one loopback CAN FD bus (sim/openarm_v1_joints.yaml, the
# vendor's ids), so the start-up verification reads every motor's CTRL_MODE,
# PMAX, VMAX, TMAX, ESC_ID and MST_ID before the loop starts. From t = 2 s the
# environment pushes the hand TCP along +y (a force ramping to 5 N); the
# nullspace optimisation (eq. 9-10) turns the redundant joints so that sigma
# along the push grows.
#   stiffrt --config config/demo_openarm_sim.yaml --lockstep --seconds 20
# In lockstep: sigma along the push 111.9 -> 119.3 mm over the 20 s, no fault.
# Why the wrists (DM4310, 10 N·m peak, 7 N·m in the model) hold this Kc:
#   stiffrt-analyze region --config config/robots/openarm_v1_right.yaml \
#     --kc 300,300,300,5,5,5 --q-deg 30,10,-30,60,40,-20,30 --direction 0,1,0,0,0,0
# gives sigma 113.6 mm, the SFP 154 mm along y (joint 6 the first to reach
# its limit: a 46 N push), the SFR 186 mm (55.7 N, the Jacobian loses rank
# first, the wrists at most 6.75 N·m); the 5 N push needs 16.7 mm and less
# than 1 N·m of each wrist (docs/openarm.md).
robot:
  model: robots/openarm_v1_right.yaml
joint_bus_map: sim/openarm_v1_joints.yaml   # its URI is not opened: the simulation section replaces the bus
controller:
  stiffness: [300, 300, 300, 5, 5, 5]   # N/m (N·m/rad)
  damping_ratio: 0.3
  nullspace:
    gain: 20.0
    damping_Nms_rad: 0.02
limits:
  torque_rate_Nm_s: 500
loop:
  rate_hz: 1000
  activate_after_s: 0.5
safety:
  # The description's limits are the arm's mechanical stops (the vendor's
  # zero calibration drives joints into them at the same angles): a joint
  # resting on its stop, joint 4 at 0 with the elbow straight, reads a hair
  # past the limit. 0.03 rad (1.7 deg) of it is the stop, not a fault.
  position_limit_margin_rad: 0.03
  stale_feedback_ticks: 5
  missed_deadline_burst: 50
  fault_action: damping_only
  fault_damping_Nms_rad: 0.05
  hold_damping_per_s: 100
lcm:
  allow_without_telemetry: true
simulation:
  model: robots/openarm_v1_right.yaml
  joint_map: sim/openarm_v1_joints.yaml
  rate_hz: 1000
  substeps: 10
  seed: 1
  initial_q: [0.5236, 0.1745, -0.5236, 1.0472, 0.6981, -0.3491, 0.5236]   # 30, 10, -30, 60, 40, -20, 30 deg
  actuator: {time_constant_s: 0.0005}
  sensors: {torque_noise_Nm: 0.01, velocity_noise_rad_s: 0.0, encoder_counts_per_rev: 524288}
  friction: {enabled: true, coulomb_smoothing_rad_s: 0.001}
  drive: {watchdog_ticks: 20}
  environment:
    type: force
    direction: [0.0, 1.0, 0.0]
    profile: ramp
    amplitude: 5      # N
    rate: 5.0         # N/s
    start_s: 2.0
