# The ABDOB paper's acceleration-based disturbance observer (Fig. 2, eqs. 10-13) on the
# Cartesian PD of planar_2link_cartesian_pd.yaml, with its gains unchanged (the paper
# runs "the same experiment"): tau_bar = J^T F - D_hat, D_hat from the hand's
# accelerometer, rotated into the base frame with the encoder angles and gravity added
# back by the controller (our choice: seed 002, section 2.3, does not say how gravity
# leaves the accelerometer's signal).
based_on: planar_2link_cartesian_pd.yaml
law: abdob
abdob:
  accelerometer: tip                # the handshake's name for it, on link2
  axes_rpy_deg: [0, 0, 0]           # mounted along the forearm's axes
  nominal_mass_kg: 1.0              # the paper's M* = I (seed 002, section 2.2)
  # Q (default): eq. 16 on J^T M* X'' - tau_bar(k-1), the standard DOB, stable to
  # M*/M = 12.8; literal: eq. 16 on X'' alone, an integrator stable only for M*/M < 0.163
  # (our analysis of eq. 10 (seed 002, section 2.3) on a 1-DOF mass with eq. 16, not the
  # paper's; the arm's smallest Cartesian mass is about 1.6 kg).
  form: q
  filter:
    cutoff_hz: 2.0                  # eq. 15-16 at the 10 ms period
    coefficients: exact             # full precision (our choice); 'printed' for eq. 16's digits
