# The extrapolation drops of the beyond-the-paper study (config beyond.extrapolation) as a study:
# densities above the campaign's range on the campaign's bed and settings. They are the
# campaign's own extra drops, read from results/drops/, never run again.
description: >-
  Drops outside the campaign's density range (50 to 60 kg/m^3), on which models trained on
  the campaign are tested beyond what they have seen.
# Its drops are the campaign's own extra drops, on config.yaml's path (since 2026-12-21 the
# fast path; the beyond section's extrapolation reads the same three).
factors:
  - key: density_kg_m3
    label: rho
    values: [50, 55, 60]
