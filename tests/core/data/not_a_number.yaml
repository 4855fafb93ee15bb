# A length that is not a number.
kinematics: planar
task: planar_xy
gravity_mps2: [0, 0, -9.81]
joints:
  - name: joint1
    length_m: long
    torque_limit_Nm: 3
    link: {mass_kg: 0.3, com_m: [0.07, 0, 0], inertia_kgm2: [1e-5, 5e-4, 5e-4, 0, 0, 0]}
