# joint1 has no link: inertia is required.
kinematics: planar
task: planar_xy
gravity_mps2: [0, 0, -9.81]
joints:
  - name: joint1
    length_m: 0.14
    torque_limit_Nm: 3
  - name: joint2
    length_m: 0.12
    torque_limit_Nm: 2
    link: {mass_kg: 0.2, com_m: [0.06, 0, 0], inertia_kgm2: [1e-5, 2e-4, 2e-4, 0, 0, 0]}
