# The DFF paper's dynamic feedforward (seed 001, section Dynamic Feed Forward (DFF) Controller;
# its eqs. 18-20 are missing from the text, our reading is Craig's section 10.8 form):
# the nominal model on the desired path only, a torque table computed before the motion,
# plus a joint PD in torque units critically damped at each joint's largest nominal
# inertia along the path (Kp~ = D omega^2, Kv~ = 2 omega D), with CTC's omega.
based_on: rv2aj_ctc.yaml
law: dff
