# The campaign on LAMMPS, the paper's own engine, in true 2D (simulation.engine): the same
# densities and the same bed, so that what differs is the engine. Its drops fall on the bed
# LIGGGHTS settles (seeded: the shipped bed, byte for byte), brought into LAMMPS with every digit
# (rule import_bed, results/lammps/bed/lammps/). docs/simulation.md, "LAMMPS as a second engine".
#   make CONFIG=config/lammps.yaml
# A LAMMPS drop falls on its own (no shared free fall) and runs on one rank.

results_dir: results/lammps

simulation:
  engine: lammps

drop:
  shared_free_fall: false
