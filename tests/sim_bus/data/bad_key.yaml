# A config with an unknown key (for the stiffrt-sim exit-code test).
model: builtin:paper_2link
joint_map: planar2_joints.yaml
substeps: 10
sub_steps: 5
