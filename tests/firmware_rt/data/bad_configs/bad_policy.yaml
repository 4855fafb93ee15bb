# expect: rt.policy: unknown value 'always'; expected enforce or best_effort
robot: {model: ../models/planar_2link.urdf}
joint_bus_map: {joints: []}
controller: {stiffness: [100]}
rt: {policy: always}
