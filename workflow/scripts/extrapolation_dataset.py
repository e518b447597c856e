"""Snakemake adapter of rule extrapolation_dataset: labels and features of the extra drops
(beyond.extrapolation.densities_kg_m3), laid out as dataset/drops.csv and features.csv."""
import pandas as pd

from penetration.analysis import dataset
from penetration.analysis import trajectory
from penetration.simulation.campaign import density_key
from penetration.runtime import atomic_path, logged, read_csv, read_json


def main(snakemake):
    # Extra drops are numbered from here, far from the campaign's 0..size-1.
    FIRST_EXTRA_ID = 100000

    with logged(snakemake.log[0]) as log:
        keys = [density_key(float(rho)) for rho in snakemake.params.densities_kg_m3]
        extra = pd.DataFrame({"drop_id": range(FIRST_EXTRA_ID, FIRST_EXTRA_ID + len(keys)),
                              "density_key": keys, "density_kg_m3": [float(k) for k in keys]})
        trajectories = {dataset.density_key_of_path(p): trajectory.read(p)
                        for p in snakemake.input.trajectories}
        stops = {dataset.density_key_of_path(p): dataset.load_stop(p)
                 for p in snakemake.input.stops}
        # Drops outside the campaign table fall on bed 0 (penetration/simulation/beds.py).
        bed_zero = (read_csv(snakemake.input.grains), read_json(snakemake.input.bed))
        drops, features, _ = dataset.build(extra, trajectories, stops, {0: bed_zero},
                                           snakemake.params.settings)
        for table, path in ((drops, snakemake.output.drops), (features, snakemake.output.features)):
            with atomic_path(path) as tmp:
                table.to_csv(tmp, index=False, float_format="%.10g")
        log.info("%d extra drops: %s", len(drops),
                 ", ".join(f"{r.density_key} kg/m^3 -> {r.penetration_depth_m * 1e3:.1f} mm"
                           for r in drops.itertuples()))


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
