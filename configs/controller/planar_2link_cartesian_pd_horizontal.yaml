# The Cartesian PD of planar_2link_cartesian_pd.yaml for the horizontal plane
# (emulator/planar_2link_horizontal.yaml), its gains calibrated on the same PD row for
# that plane (seed 002, sections 3.1 and 4.1, does not state the plane: our choice).
based_on: planar_2link_cartesian_pd.yaml
gravity_mps2: [0.0, 9.81, 0.0]
# Calibrated as the vertical ones (x 1.540, y 2.915 mm against 1.537, 2.912): here the
# PD's error is the harmonic drives' friction alone.
cartesian_pd:
  kp_n_per_m: [1380, 0, 730]
  kd_ns_per_m: [94, 0, 78]
