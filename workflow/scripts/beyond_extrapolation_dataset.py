"""Snakemake adapter of rule extrapolation_dataset: labels and features of the extra drops
(beyond.extrapolation.densities_kg_m3), laid out as dataset/drops.csv and features.csv."""
import pandas as pd

from penetration import dataset, trajectory
from penetration.campaign import density_key
from penetration.runtime import atomic_path, logged, read_json

# Extra drops are numbered from here, far from the campaign's 0..size-1.
FIRST_EXTRA_ID = 100000

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    keys = [density_key(float(rho)) for rho in snakemake.params.densities_kg_m3]  # noqa: F821
    extra = pd.DataFrame({"drop_id": range(FIRST_EXTRA_ID, FIRST_EXTRA_ID + len(keys)),
                          "density_key": keys, "density_kg_m3": [float(k) for k in keys]})
    trajectories = {dataset.density_key_of_path(p): trajectory.read(p)
                    for p in snakemake.input.trajectories}  # noqa: F821
    stops = {dataset.density_key_of_path(p): dataset.load_stop(p)
             for p in snakemake.input.stops}  # noqa: F821
    # Drops outside the campaign table fall on bed 0 (penetration/beds.py).
    bed_zero = (pd.read_csv(snakemake.input.grains), read_json(snakemake.input.bed))  # noqa: F821
    drops, features, _ = dataset.build(extra, trajectories, stops, {0: bed_zero},
                                       snakemake.params.settings)  # noqa: F821
    for table, path in ((drops, snakemake.output.drops), (features, snakemake.output.features)):  # noqa: F821
        with atomic_path(path) as tmp:
            table.to_csv(tmp, index=False, float_format="%.10g")
    log.info("%d extra drops: %s", len(drops),
             ", ".join(f"{r.density_key} kg/m^3 -> {r.penetration_depth_m * 1e3:.1f} mm"
                       for r in drops.itertuples()))
