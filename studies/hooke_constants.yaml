# The Hooke contact constants per pair of atom types (liggghts.hooke_constants: per_type_pair,
# a table computed once for hooke/stiffness) against LIGGGHTS deriving them at every contact and
# step (per_contact, every shipped drop): the same physics, 1.5x faster, with trajectories that
# part by round-off and then by the chaos of the drop. So the two are compared as ensembles: ten
# replicates at each of three densities, the release point shifted by -1 ... +1.25 um. The
# per_contact drops are the chaos ensembles' (studies/chaos_ensembles.yaml); 30 drops are new.
description: >-
  Does giving LIGGGHTS the Hooke constants as a table per pair of atom types, instead of
  deriving them at every contact, change the maximum penetration or the six features beyond
  what the chaos of a drop does?
factors:
  - key: liggghts.hooke_constants
    label: hooke
    values: [per_contact, per_type_pair]
  - key: density_kg_m3
    label: rho
    values: [10, 27.5, 45]
replicates:
  release_x_offsets_um: [-1, -0.75, -0.5, -0.25, 0, 0.25, 0.5, 0.75, 1, 1.25]
twins:
  factors: [hooke]
