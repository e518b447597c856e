# Independent beds (issue 9): the paper's campaign with a freshly settled, seeded bed under
# every drop instead of one shared bed. Merged on top of config.yaml:
#   snakemake -j2 --configfile config/independent_beds.yaml
# The first `campaign.size` densities equal the first drops of the shared campaign (same
# campaign.seed), so every drop here has a twin at the same density on the shared bed; the
# shared campaign's "Beyond the paper" section compares the two (rule independent_beds).
# 30 drops: each costs a settle (~2 min) and a drop (~2 min), ~1 h on two cores. Raising the
# size keeps the drops already run (bed k always has seed bed.seed + 1000 k).
results_dir: results/independent_beds

# Its drops ran with the per-contact Hooke constants, each with its own free fall (every drop
# before 2026-12-21; config.yaml's fast path since, studies/fast_drops.yaml compares the two).
# A shared free fall would not save anything here: every bed has one drop.
liggghts:
  hooke_constants: per_contact

drop:
  shared_free_fall: false

campaign:
  size: 30
  beds: per_drop

# No extra extrapolation drops and no replicate drops on these beds; nothing to compare with.
beyond:
  extrapolation:
    densities_kg_m3: []
  noise_floor:
    members_csv: null
  independent_beds:
    results_dir: null
