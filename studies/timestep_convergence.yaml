# The time-step convergence of the drops: replicate ensembles at the campaign's step and at
# twice it, on the campaign's bed (a drop's time step leaves the bed as it is). The drops are
# chaotic, so each density is dropped with the release point shifted by up to ~1 um and the
# ensembles are compared: the means within their standard errors, the spreads by their ratio.
description: >-
  Does doubling the drops' time step (1 to 2 us) change the maximum penetration or the six
  features beyond what the chaos of a drop does?
# Its drops ran with the per-contact Hooke constants, each with its own free fall: the path of
# every drop before 2026-12-21 (studies/fast_drops.yaml compares it with config.yaml's fast path).
base:
  liggghts: {hooke_constants: per_contact}
  drop: {shared_free_fall: false}
factors:
  - key: simulation.drop_timestep_s
    label: dt
    values: [1.0e-6, 2.0e-6]
  - key: density_kg_m3
    label: rho
    values: [10, 27.5, 45]
design:
  kind: table
  rows:
    - {dt: [1.0e-6, 2.0e-6], rho: 10, dx: [-1, -0.75, -0.5, -0.25, 0, 0.25, 0.5, 0.75, 1, 1.25]}
    - {dt: [1.0e-6, 2.0e-6], rho: [27.5, 45], dx: [-1, -0.5, 0, 0.5, 1]}
