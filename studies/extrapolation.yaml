# The extrapolation drops of the beyond-the-paper study (config beyond.extrapolation) as a study:
# densities above the campaign's range on the campaign's bed and settings. They are the
# campaign's own extra drops, read from results/drops/, never run again.
description: >-
  Drops outside the campaign's density range (50 to 60 kg/m^3), on which models trained on
  the campaign are tested beyond what they have seen.
# Its drops ran with the per-contact Hooke constants, each with its own free fall: the path of
# every drop before 2026-12-21 (studies/fast_drops.yaml compares it with config.yaml's fast path).
base:
  liggghts: {hooke_constants: per_contact}
  drop: {shared_free_fall: false}
factors:
  - key: density_kg_m3
    label: rho
    values: [50, 55, 60]
