"""Snakemake adapter of rule sweep_windows: one table of test scores against the window T_MAX."""
from penetration import models
from penetration.runtime import logged

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    sweep = models.collect_sweep(snakemake.input.metrics)  # noqa: F821
    models.write_sweep(snakemake.output.sweep, sweep)  # noqa: F821
    log.info("sweep of %d windows x %d models", sweep["window_s"].nunique(),
             sweep["model"].nunique())
