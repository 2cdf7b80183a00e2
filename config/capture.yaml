# Capture-region defaults used by every `pushgrasp` command (override with --config).
# Units: metres, radians unless a key says deg.
bounds:
  mu_max: 0.5          # upper bound of the finger-object friction coefficient
  mu_levels: 3         # friction values simulated in [0, mu_max]: 0, 0.25, 0.5
  c_fractions: [0.4, 1.0]  # limit-surface ratio c as fractions of its periphery bound
  step: 0.002          # integration step (m)
grid:
  dmax: 1.0            # D_max: the push the region is precomputed for (m)
  dy: 0.002            # lateral spacing of simulated push lines (m)
  dtheta_deg: 7.5      # orientation spacing for non-round objects (deg)
