# The independent-bed campaign (config/independent_beds.yaml) as a study: the campaign's first
# 30 densities, each on a bed of its own, settled with the seed bed.seed + 1000 (k + 1) of bed k
# (penetration/simulation/beds.py). Its beds and drops were run by that campaign; `make
# adopt-drops NAME=independent_beds SOURCE=config/independent_beds.yaml` links them into the
# shared store rather than running them again.
description: >-
  Does one shared bed bias the models? The campaign's first 30 drops again, each on a freshly
  settled bed of its own.
# Its drops ran with the per-contact Hooke constants, each with its own free fall: the path of
# every drop before 2026-12-21 (studies/fast_drops.yaml compares it with config.yaml's fast path).
base:
  liggghts: {hooke_constants: per_contact}
  drop: {shared_free_fall: false}
factors:
  - key: bed.seed
    label: seed
    values: [15486863, 15487863, 15488863, 15489863, 15490863, 15491863, 15492863, 15493863, 15494863, 15495863, 15496863, 15497863, 15498863, 15499863, 15500863, 15501863, 15502863, 15503863, 15504863, 15505863, 15506863, 15507863, 15508863, 15509863, 15510863, 15511863, 15512863, 15513863, 15514863, 15515863]
  - key: density_kg_m3
    label: rho
    values: [17.199, 35.859, 14.390, 28.097, 10.678, 20.959, 37.359, 15.472, 25.461, 33.514, 37.587, 42.745, 25.502, 31.885, 31.339, 37.963, 40.691, 36.634, 41.244, 31.016, 34.549, 38.194, 35.460, 41.907, 13.831, 27.914, 10.132, 25.411, 27.822, 12.141]
design:
  kind: table
  rows:
    - {seed: 15486863, rho: 17.199}
    - {seed: 15487863, rho: 35.859}
    - {seed: 15488863, rho: 14.390}
    - {seed: 15489863, rho: 28.097}
    - {seed: 15490863, rho: 10.678}
    - {seed: 15491863, rho: 20.959}
    - {seed: 15492863, rho: 37.359}
    - {seed: 15493863, rho: 15.472}
    - {seed: 15494863, rho: 25.461}
    - {seed: 15495863, rho: 33.514}
    - {seed: 15496863, rho: 37.587}
    - {seed: 15497863, rho: 42.745}
    - {seed: 15498863, rho: 25.502}
    - {seed: 15499863, rho: 31.885}
    - {seed: 15500863, rho: 31.339}
    - {seed: 15501863, rho: 37.963}
    - {seed: 15502863, rho: 40.691}
    - {seed: 15503863, rho: 36.634}
    - {seed: 15504863, rho: 41.244}
    - {seed: 15505863, rho: 31.016}
    - {seed: 15506863, rho: 34.549}
    - {seed: 15507863, rho: 38.194}
    - {seed: 15508863, rho: 35.460}
    - {seed: 15509863, rho: 41.907}
    - {seed: 15510863, rho: 13.831}
    - {seed: 15511863, rho: 27.914}
    - {seed: 15512863, rho: 10.132}
    - {seed: 15513863, rho: 25.411}
    - {seed: 15514863, rho: 27.822}
    - {seed: 15515863, rho: 12.141}
# Each drop's twin: the same density on the campaign's shared bed (the campaign's own drop).
twins:
  factors: [seed]
