# Ten replicate drops at each of three densities on the campaign's bed and settings, the release
# point shifted by -1 ... +1.25 um: the chaos ensembles every change of the drops' physics or
# numerics is compared with (a faster contact model, a shared pre-contact restart). The 20 drops
# of studies/noise_floor.yaml are among them; 10 are new (the extra shifts at 27.5 and 45).
description: >-
  How far apart do drops land that differ only by a micrometre shift of the release point,
  with ten replicates at every density?
# Its drops ran with the per-contact Hooke constants, each with its own free fall: the path of
# every drop before 2026-12-21 (studies/fast_drops.yaml compares it with config.yaml's fast path).
base:
  liggghts: {hooke_constants: per_contact}
  drop: {shared_free_fall: false}
factors:
  - key: density_kg_m3
    label: rho
    values: [10, 27.5, 45]
replicates:
  release_x_offsets_um: [-1, -0.75, -0.5, -0.25, 0, 0.25, 0.5, 0.75, 1, 1.25]
