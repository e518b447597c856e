"""Snakemake adapter: the noise floor of the chaotic drops beside the models' errors (beyond 4)."""
import pandas as pd

from penetration import beyond_plots, noise_floor, plotting
from penetration.runtime import logged, read_json

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    i = snakemake.input  # noqa: F821
    members = None
    if "members" in i.keys():
        members = noise_floor.reference_members(noise_floor.read_members(i.members),
                                                snakemake.params.setting)  # noqa: F821
    fig = beyond_plots.noise_floor_figure(members, plotting.read_drops(i.drops),
                                          read_json(i.noise), pd.read_csv(i.bootstrap),
                                          pd.read_csv(i.kfold))
    plotting.save_figure(fig, snakemake.output.pdf, snakemake.output.png,  # noqa: F821
                         snakemake.params.dpi)  # noqa: F821
    log.info("noise floor figure, %s replicate drops",
             "no" if members is None else len(members))
