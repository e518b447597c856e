# The paper's campaign as it ran until 2026-12-21: the same 100 densities on the same bed, with
# the per-contact Hooke constants and each drop's own free fall (the path of every drop before
# config.yaml's defaults became the fast path). Each drop is twinned with the campaign's drop of
# its density (the fast path), so the comparison gives the paired differences of the label and the
# features against the chaos floor and the paper's models trained on each. Its drops were the
# shipped campaign's (results/drops/ until then), linked into the store with `make adopt-drops
# NAME=per_contact_campaign SOURCE=<an overlay: liggghts.hooke_constants: per_contact,
# drop.shared_free_fall: false>` before the campaign reran; nothing was run for it.
description: >-
  Does the campaign on the fast path (the Hooke constants as a table, the free fall shared) give
  the drops, the features and the models of the campaign as it ran before, drop by drop?
factors:
  - key: liggghts.hooke_constants
    label: hooke
    values: [per_contact]
  - key: drop.shared_free_fall
    label: fall
    values: [false]
  - key: density_kg_m3
    label: rho
    values: [17.199, 35.859, 14.390, 28.097, 10.678, 20.959, 37.359, 15.472, 25.461, 33.514,
             37.587, 42.745, 25.502, 31.885, 31.339, 37.963, 40.691, 36.634, 41.244, 31.016,
             34.549, 38.194, 35.460, 41.907, 13.831, 27.914, 10.132, 25.411, 27.822, 12.141,
             29.144, 33.253, 11.622, 17.658, 42.229, 38.493, 33.695, 38.697, 23.720, 36.298,
             29.982, 22.954, 15.979, 18.224, 15.094, 31.397, 15.144, 30.983, 39.743, 29.592,
             12.858, 28.647, 33.503, 32.331, 14.971, 26.651, 10.648, 14.314, 22.504, 34.700,
             23.462, 22.505, 19.993, 31.953, 17.442, 16.866, 44.444, 16.115, 13.358, 13.526,
             24.764, 23.806, 14.976, 25.041, 25.474, 37.788, 23.758, 20.126, 26.141, 17.538,
             30.532, 29.220, 10.500, 21.884, 39.828, 44.485, 23.136, 40.797, 17.386, 44.672,
             35.724, 20.163, 41.435, 22.668, 29.787, 32.469, 14.050, 23.418, 33.159, 13.980]
# Each drop's twin: the same density on config.yaml's path, the campaign's own drop.
twins:
  factors: [hooke, fall]
