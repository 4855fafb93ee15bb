# expect: link 'panda_thumb': tip link does not exist in the URDF; leaves below 'panda_link0': 'panda_hand_tcp', 'panda_left_finger', 'panda_right_finger'
# names: franka_panda.urdf
robot: {model: ../../../../config/robots/franka_panda.urdf, tip_link: panda_thumb}
joint_bus_map: ../../../../config/sim/franka_panda_joints.yaml
controller: {stiffness: [1500, 1500, 1500, 20, 20, 20]}
lcm: {url: 'memq://'}
simulation:
  model: ../../../../config/robots/franka_panda.yaml
  joint_map: ../../../../config/sim/franka_panda_joints.yaml
  rate_hz: 1000
