"""Snakemake adapter: labels, contact times and features of every drop into the dataset tables."""
import pandas as pd

from penetration import dataset, trajectory
from penetration.runtime import atomic_path, logged, read_json, write_json

with logged(snakemake.log[0]) as log:
    campaign = pd.read_csv(snakemake.input.campaign, dtype={"density_key": str})
    trajectories = {dataset.density_key_of_path(p): trajectory.read(p) for p in snakemake.input.trajectories}
    stops = {dataset.density_key_of_path(p): dataset.load_stop(p) for p in snakemake.input.stops}
    drops, features, summary = dataset.build(
        campaign, trajectories, stops, pd.read_csv(snakemake.input.grains), read_json(snakemake.input.bed),
        snakemake.params.settings)
    for table, path in ((drops, snakemake.output.drops), (features, snakemake.output.features)):
        with atomic_path(path) as out:
            table.to_csv(out, index=False, float_format="%.10g")
    write_json(snakemake.output.summary, summary)
    log.info("%d drops (%d capped, %d excluded), %d feature rows", summary["drops"],
             summary["capped_drops"], summary["excluded_drops"], len(features))
