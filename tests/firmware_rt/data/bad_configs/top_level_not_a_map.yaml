# expect: (top level): got - robot
- robot
- controller
