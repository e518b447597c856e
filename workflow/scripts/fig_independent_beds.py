"""Snakemake adapter: the twin drops on a shared bed and on a bed each, and both models' scores."""
import pandas as pd

from penetration import beyond_plots, plotting
from penetration.runtime import logged, read_json

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    i = snakemake.input  # noqa: F821
    summary = read_json(i.summary)
    fig = beyond_plots.independent_beds_figure(pd.read_csv(i.paired), pd.read_csv(i.scores), summary)
    plotting.save_figure(fig, snakemake.output.pdf, snakemake.output.png,  # noqa: F821
                         snakemake.params.dpi)  # noqa: F821
    log.info("independent-beds figure, %s twin drops", summary.get("n_pairs", "no"))
