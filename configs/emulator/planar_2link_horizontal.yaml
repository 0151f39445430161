# The 2-link arm of planar_2link.yaml with its plane of motion horizontal: seed 002 does
# not state its plane, so we offer both (our choice; section 4.3's "moves in free space,
# no typical disturbance" leans this way). Gravity along the joint axes (the base y axis) loads the bearings only;
# the arm then meets friction and its own inertia, no gravity torque. Everything else,
# the unit as built included, is the vertical arm's.
based_on: planar_2link.yaml
gravity_mps2: [0.0, 9.81, 0.0]
