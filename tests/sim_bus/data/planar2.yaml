# A small simulator config that needs no model file (used by the stiffrt-sim tests).
model: builtin:paper_2link
joint_map: planar2_joints.yaml
rate_hz: 1000
substeps: 10
seed: 7
initial_q: [0.2, 0.4]
drive: {watchdog_ticks: 50}
