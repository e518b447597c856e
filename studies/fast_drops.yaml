# The two ways a drop runs faster, as ensembles against the drops as shipped: the Hooke contact
# constants as a table per pair of atom types (liggghts.hooke_constants: per_type_pair, computed
# once for hooke/stiffness instead of at every contact and step) and the intruder's free fall
# run once and shared (drop.shared_free_fall). Both are the same physics; the trajectories part
# by round-off from the first contact on and then by the chaos of the drop, so each is judged by
# ten replicates at each of three densities (release point shifted by -1 ... +1.25 um): the
# table against the per-contact constants, then the shared fall against the table path alone.
# The per-contact drops are the chaos ensembles' (studies/chaos_ensembles.yaml).
description: >-
  Do the fast drops, with the Hooke constants as a table and with the free fall shared, land
  where the shipped drops land, within the chaos of a drop?
# The reference levels, compared with: the drops as shipped before 2026-12-21 (config.yaml's
# defaults since then are the fast path).
base:
  liggghts: {hooke_constants: per_contact}
  drop: {shared_free_fall: false}
factors:
  - key: liggghts.hooke_constants
    label: hooke
    values: [per_contact, per_type_pair]
  - key: drop.shared_free_fall
    label: fall
    values: [false, true]
  - key: density_kg_m3
    label: rho
    values: [10, 27.5, 45]
replicates:
  release_x_offsets_um: [-1, -0.75, -0.5, -0.25, 0, 0.25, 0.5, 0.75, 1, 1.25]
design:
  kind: table
  rows:
    - {hooke: per_contact, fall: false, rho: [10, 27.5, 45]}
    - {hooke: per_type_pair, fall: false, rho: [10, 27.5, 45]}
    - {hooke: per_type_pair, fall: true, rho: [10, 27.5, 45]}
    # Ten more release shifts at 10 kg/m^3 with and without the shared fall: at ten replicates
    # the fall's dx(50 ms) was 2.7 standard errors from the table path's.
    - {hooke: per_type_pair, fall: [false, true], rho: 10, dx: [-2.25, -2, -1.75, -1.5, -1.25, 1.5, 1.75, 2, 2.25, 2.5]}
