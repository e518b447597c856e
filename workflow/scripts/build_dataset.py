"""Snakemake adapter: labels, contact times and features of every drop into the dataset tables."""
import pandas as pd

from penetration.analysis import dataset
from penetration.analysis import trajectory
from penetration.simulation.beds import bed_id_of_dir
from penetration.runtime import atomic_path, logged, read_csv, read_json, write_json


def main(snakemake):
    with logged(snakemake.log[0]) as log:
        campaign = pd.read_csv(snakemake.input.campaign, dtype={"density_key": str})
        trajectories = {dataset.density_key_of_path(p): trajectory.read(p) for p in snakemake.input.trajectories}
        stops = {dataset.density_key_of_path(p): dataset.load_stop(p) for p in snakemake.input.stops}
        beds = {bed_id_of_dir(folder): (read_csv(grains), read_json(meta))
                for folder, grains, meta in zip(snakemake.params.bed_dirs, snakemake.input.grains, snakemake.input.beds)}
        drops, features, summary = dataset.build(campaign, trajectories, stops, beds, snakemake.params.settings)
        for table, path in ((drops, snakemake.output.drops), (features, snakemake.output.features)):
            with atomic_path(path) as out:
                table.to_csv(out, index=False, float_format="%.10g")
        write_json(snakemake.output.summary, summary)
        log.info("%d drops on %d bed(s) (%d capped, %d excluded), %d feature rows", summary["drops"], summary["beds"],
                 summary["capped_drops"], summary["excluded_drops"], len(features))


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
