"""Snakemake adapter: confidence intervals of the scores and the learning curve (beyond 3)."""
import pandas as pd

from penetration import beyond_plots, plotting
from penetration.runtime import logged, read_json

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    i = snakemake.input  # noqa: F821
    fig = beyond_plots.uncertainty_figure(pd.read_csv(i.bootstrap), pd.read_csv(i.folds),
                                          pd.read_csv(i.kfold), pd.read_csv(i.curve),
                                          read_json(i.noise))
    plotting.save_figure(fig, snakemake.output.pdf, snakemake.output.png,  # noqa: F821
                         snakemake.params.dpi)  # noqa: F821
    log.info("uncertainty figure written")
