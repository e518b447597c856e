"""Snakemake adapter: extrapolation in density, trained below a threshold (beyond 2)."""
import pandas as pd

from penetration import beyond_plots, plotting
from penetration.runtime import logged, read_json

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    i = snakemake.input  # noqa: F821
    predictions = pd.read_csv(i.predictions)
    details = read_json(i.details)
    fig = beyond_plots.extrapolation_figure(predictions, plotting.read_drops(i.drops),
                                            details["train_below_kg_m3"])
    plotting.save_figure(fig, snakemake.output.pdf, snakemake.output.png,  # noqa: F821
                         snakemake.params.dpi)  # noqa: F821
    log.info("extrapolation figure: %d predictions", len(predictions))
