"""Snakemake adapter: the campaign's dataset and trajectories as a Frictionless Data Package."""
from pathlib import Path

from penetration.publish import data_package
from penetration.runtime import logged, read_json
from penetration.vocabulary import read_drops


def main(snakemake):
    with logged(snakemake.log[0]) as log:
        root = Path(snakemake.output.package).parent
        keys = list(read_drops(snakemake.input.drops)["density_key"])
        tables = data_package.dataset_tables() + [data_package.trajectory_table(key) for key in keys]
        metadata = [read_json(path) for path in (*snakemake.input.beds, *snakemake.input.stops)]
        described = data_package.package(
            root, "penetration-campaign",
            f"Maximum penetration of a circular intruder: {len(keys)} simulated drops",
            "The campaign's drops (one row each: intruder density, maximum penetration, stop), the "
            "kinematic features of every early window, and every drop's trajectory; SI units.",
            tables, snakemake.params.settings, snakemake.params.bed_seeds, metadata)
        data_package.write(snakemake.output.package, described)
        log.info("%d resources, version %s", len(described["resources"]), described["version"])


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
