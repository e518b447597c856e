"""Snakemake adapter: a study's dataset as a Frictionless Data Package (its drops and features)."""
from pathlib import Path

from penetration.publish import data_package
from penetration.runtime import logged, read_json


def main(snakemake):
    with logged(snakemake.log[0]) as log:
        p = snakemake.params
        root = Path(snakemake.output.package).parent
        tables = data_package.dataset_tables(p.factors, study=True)
        metadata = [read_json(path) for path in (*snakemake.input.beds, *snakemake.input.stops)]
        described = data_package.package(
            root, f"penetration-study-{p.name.replace('_', '-')}", f"Study {p.name}: {p.description}",
            "The study's drops (one row each, with its factor levels and where its drop and bed are "
            "under results_dir) and the kinematic features of every early window; SI units.",
            tables, p.settings, p.bed_seeds, metadata)
        data_package.write(snakemake.output.package, described)
        log.info("%d resources, version %s", len(described["resources"]), described["version"])


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
