# The calibration of the constants the paper does not give (friction, restitution, stiffness):
# each setting settles a bed of its own and drops three densities on it; the contact time and
# the depths are compared with the paper's (contact 26.16 +- 0.43 ms; d_pen ~10 mm at 10 kg/m^3
# and ~55 mm at 45 kg/m^3). The first row is the campaign's setting, on the campaign's bed; the
# last two were dropped with a 2 us step (their beds settled at the campaign's 1 us).
description: >-
  Which friction, restitution and stiffness give the paper's contact time and depths?
# Its drops ran with the per-contact Hooke constants, each with its own free fall: the path of
# every drop before 2026-12-21 (studies/fast_drops.yaml compares it with config.yaml's fast path).
base:
  liggghts: {hooke_constants: per_contact}
  drop: {shared_free_fall: false}
factors:
  - key: material.friction
    label: mu
    values: [0.3, 0.15, 0.2]
  - key: material.youngs_modulus_Pa
    label: young
    values: [5.0e+6, 2.0e+7]
  - key: material.restitution
    label: e
    values: [0.5, 0.3]
  - key: simulation.drop_timestep_s
    label: dt
    values: [1.0e-6, 2.0e-6]
  - key: density_kg_m3
    label: rho
    values: [10, 27.5, 45]
design:
  kind: table
  rows:
    - {mu: 0.3, young: 5.0e+6, e: 0.5, dt: 1.0e-6, rho: [10, 27.5, 45]}
    - {mu: 0.15, young: 5.0e+6, e: 0.5, dt: 1.0e-6, rho: [10, 27.5, 45]}
    - {mu: 0.3, young: 2.0e+7, e: 0.5, dt: 1.0e-6, rho: [10, 27.5, 45]}
    - {mu: 0.2, young: 5.0e+6, e: 0.5, dt: 2.0e-6, rho: [10, 27.5, 45]}
    - {mu: 0.15, young: 5.0e+6, e: 0.3, dt: 2.0e-6, rho: [10, 27.5, 45]}
