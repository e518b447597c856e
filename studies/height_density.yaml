# Drop height x intruder density on the shared bed: 4 release gaps x 10 densities = 40 drops.
# The densities are the campaign's own drops nearest ten even steps over [10, 45] kg/m^3, so
# the 1 mm row (the paper's gap) is the campaign's drops, reused, and 30 drops are new.
description: >-
  How the maximum penetration scales with drop height and intruder density, against the
  depth law of Uehara et al. (PRL 90, 194301, 2003) and the stopping time of Ambroso et al.
# Its drops ran with the per-contact Hooke constants, each with its own free fall: the path of
# every drop before 2026-12-21 (studies/fast_drops.yaml compares it with config.yaml's fast path).
base:
  liggghts: {hooke_constants: per_contact}
  drop: {shared_free_fall: false}
factors:
  - key: drop.gap_m          # release gap above y_sup: impact speeds ~0.14 to ~1.4 m/s
    label: gap
    values: [0.001, 0.01, 0.04, 0.1]
  - key: density_kg_m3
    label: rho
    values: [10.132, 13.831, 17.658, 21.884, 25.502, 29.592, 33.253, 37.359, 41.244, 44.672]
analyses: [impact_scaling]
