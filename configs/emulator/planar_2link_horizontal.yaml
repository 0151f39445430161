# The 2-link arm of planar_2link.yaml with its plane of motion horizontal: the
# alternative of SEEDS-001-002.md B.6 E1 (the paper's "moves in free space, no typical
# disturbance"). Gravity along the joint axes (the base y axis) loads the bearings only;
# the arm then meets friction and its own inertia, no gravity torque. Everything else,
# the unit as built included, is the vertical arm's.
based_on: planar_2link.yaml
gravity_mps2: [0.0, 9.81, 0.0]
