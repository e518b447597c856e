# The paper's own engine against the workflow's: the same drops in LAMMPS (true 2D, sphere masses
# and inertia, simulation.engine lammps) and in LIGGGHTS (one layer of spheres), with the same
# contact law (penetration/simulation/lammps_contact.py). Two beds separate the engine from the
# bed: the campaign's LIGGGHTS bed brought into LAMMPS (rule import_bed; its grains move by tens
# of micrometres), and a bed LAMMPS settled itself from the same seeded insertion statistics
# (bed.settled_by lammps). 20 of the campaign's densities, every fifth by rank, on each; and
# ensembles at three densities for the chaos floor, the release point shifted by micrometres:
# in LIGGGHTS ten shifts (-1 ... +1.25 um: studies/fast_drops.yaml's drops, read from the store),
# in LAMMPS on the campaign's bed ten at 45 kg/m^3 and five at the others, on its own bed three. A row {engine: liggghts, bed: lammps} would add
# LIGGGHTS on LAMMPS's bed (rule export_bed), the fourth cell of engine x bed.
description: >-
  Does the engine change the study? The same drops in LAMMPS, on the campaign's bed brought
  into LAMMPS and on a bed LAMMPS settled, against LIGGGHTS.
# A LAMMPS drop runs its own free fall (the shared fall is a LIGGGHTS restart): so do the
# LIGGGHTS drops here, so that the engine is the only difference.
base:
  drop: {shared_free_fall: false}
factors:
  - key: simulation.engine
    label: engine
    values: [liggghts, lammps]
  - key: bed.settled_by
    label: bed
    values: [liggghts, lammps]
  - key: density_kg_m3
    label: rho
    # The campaign's densities of rank 3, 8, ..., 98 (of 100) and the replicate densities.
    values: [10.648, 13.358, 14.314, 15.144, 17.199, 18.224, 21.884, 23.136, 23.806, 25.474, 27.914, 29.592, 31.016, 32.331, 33.514, 35.724, 37.587, 38.697, 41.244, 44.444, 10, 27.5, 45]
replicates:
  release_x_offsets_um: [-1, -0.75, -0.5, -0.25, 0, 0.25, 0.5, 0.75, 1, 1.25]
design:
  kind: table
  rows:
    - {engine: [liggghts, lammps], bed: liggghts, rho: [10.648, 13.358, 14.314, 15.144, 17.199, 18.224, 21.884, 23.136, 23.806, 25.474, 27.914, 29.592, 31.016, 32.331, 33.514, 35.724, 37.587, 38.697, 41.244, 44.444], dx: [0]}
    - {engine: lammps, bed: lammps, rho: [10.648, 13.358, 14.314, 15.144, 17.199, 18.224, 21.884, 23.136, 23.806, 25.474, 27.914, 29.592, 31.016, 32.331, 33.514, 35.724, 37.587, 38.697, 41.244, 44.444], dx: [0]}
    - {engine: liggghts, bed: liggghts, rho: [10, 27.5, 45]}
    - {engine: lammps, bed: liggghts, rho: 45}
    - {engine: lammps, bed: liggghts, rho: [10, 27.5], dx: [-1, -0.5, 0, 0.5, 1]}
    - {engine: lammps, bed: lammps, rho: [10, 27.5, 45], dx: [-1, 0, 1]}
analyses: [engine_comparison]
