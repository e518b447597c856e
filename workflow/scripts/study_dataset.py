"""Snakemake adapter: a study's dataset tables (labels, contact times, features of both window origins)."""
from penetration.analysis import study_dataset, trajectory
from penetration.analysis.dataset import load_stop
from penetration.runtime import atomic_path, logged, read_csv, read_json, write_json


def main(snakemake):
    with logged(snakemake.log[0]) as log:
        rows = snakemake.params.plan
        folders = [row["drop_folder"] for row in rows]
        trajectories = {folder: trajectory.read(path) for folder, path in zip(folders, snakemake.input.trajectories)}
        stops = {folder: load_stop(path) for folder, path in zip(folders, snakemake.input.stops)}
        beds = {folder: (read_csv(grains), read_json(meta))
                for folder, grains, meta in zip(snakemake.params.bed_folders, snakemake.input.grains, snakemake.input.beds)}
        drops, features, summary = study_dataset.build(rows, trajectories, stops, beds, snakemake.params.settings,
                                                       snakemake.params.reference_gap_m, snakemake.params.factors)
        for table, path in ((drops, snakemake.output.drops), (features, snakemake.output.features)):
            with atomic_path(path) as out:
                table.to_csv(out, index=False, float_format="%.10g")
        write_json(snakemake.output.summary, summary)
        log.info("%d drops (%d the campaign's) on %d bed(s), %d feature rows", summary["drops"],
                 summary["in_campaign"], summary["beds"], len(features))


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
