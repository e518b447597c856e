# The chaos floor: replicate drops differing only by a shift of the release point of at most
# 1.25 um, at three densities on the campaign's bed and settings. Their within-density spread is
# the scatter no model of the early-window features can remove. These are the dt = 1 us drops
# of studies/timestep_convergence.yaml: both studies read the same drops.
description: >-
  How far apart do drops land that differ only by a micrometre shift of the release point?
# Its drops ran with the per-contact Hooke constants, each with its own free fall: the path of
# every drop before 2026-12-21 (studies/fast_drops.yaml compares it with config.yaml's fast path).
base:
  liggghts: {hooke_constants: per_contact}
  drop: {shared_free_fall: false}
factors:
  - key: density_kg_m3
    label: rho
    values: [10, 27.5, 45]
design:
  kind: table
  rows:
    - {rho: 10, dx: [-1, -0.75, -0.5, -0.25, 0, 0.25, 0.5, 0.75, 1, 1.25]}
    - {rho: [27.5, 45], dx: [-1, -0.5, 0, 0.5, 1]}
