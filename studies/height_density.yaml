# Drop height x intruder density on the shared bed: 4 release gaps x 10 densities = 40 drops.
description: >-
  How the maximum penetration scales with drop height and intruder density, against
  d ~ (rho_intr / rho_grain)^(1/2) D^(2/3) H^(1/3) (Uehara et al., PRL 90, 194301, 2003).
factors:
  - key: drop.gap_m          # release gap above y_sup: impact speeds ~0.27 to ~1.4 m/s
    label: gap
    values: [0.001, 0.01, 0.04, 0.1]
  - key: density_kg_m3
    label: rho
    linear: {start: 10, stop: 45, count: 10}
