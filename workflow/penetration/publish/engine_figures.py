"""The figure of a study's engine comparison (penetration/learning/engine_comparison.py):

(a) d_pen against the intruder density in each engine cell: its paired drops, and at the
    replicate densities each cell's ensemble (mean and +-1 sd, offset sideways to be seen);
(b) each contrast over the pairs (a cell minus LIGGGHTS on its bed; on LAMMPS's bed also LAMMPS
    minus LIGGGHTS there), per quantity, as the paired z of the mean (bars) with the +-2 band, and the sd of the differences over the chaos sd of a difference (dots, right
    axis): 1 when the engine moves a drop no more than the chaos does;
(c) the paper's models as the campaign fitted them (Random Forest), predicting each cell's paired
    drops: predicted against real d_pen;
(d) CPU time per paired drop against the density, per cell.
"""
from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from penetration.learning import engine_comparison as ec
from penetration.publish import paper_figures as paper
from penetration.publish.study_report import cell_quantities
from penetration.vocabulary import DENSITY_QUANTITY, LABEL_COLUMN, LABEL_QUANTITY, MM_PER_M

CELL_COLOURS = {("liggghts", "liggghts"): "tab:blue", ("lammps", "liggghts"): "tab:orange",
                ("lammps", "lammps"): "tab:green", ("liggghts", "lammps"): "tab:purple"}
CELL_MARKERS = {("liggghts", "liggghts"): "o", ("lammps", "liggghts"): "s", ("lammps", "lammps"): "^",
                ("liggghts", "lammps"): "D"}
Z_BAND = 2.0
Z_CLIP = 20.0  # panel (b)'s z axis


def cell_text(engine: str, settled_by: str) -> str:
    """A cell as legends and tables name it: "LAMMPS on LIGGGHTS's bed"."""
    bed = "its" if engine == settled_by else f"{settled_by.upper()}'s"
    return f"{engine.upper()} on {bed} bed"


def _colour(cell):
    return CELL_COLOURS.get(tuple(cell), "tab:gray")


def engine_figure(drops: pd.DataFrame, pairs: pd.DataFrame, predictions: pd.DataFrame, window_s: float,
                  early_fraction, late_fraction) -> Figure:
    """drops, pairs, predictions: engine_comparison/drops.csv, pairs.csv, transfer_predictions.csv."""
    paper.apply_style()
    quantities = cell_quantities(window_s, early_fraction, late_fraction)
    cells = list(dict.fromkeys(zip(drops["engine"], drops["settled_by"])))
    fig = paper.new_figure(paper.FULL_WIDTH_IN, 5.6)
    (a, b), (c, d) = fig.subplots(2, 2)
    span = float(drops["density_kg_m3"].max() - drops["density_kg_m3"].min()) or 1.0
    for k, cell in enumerate(cells):
        part = drops[(drops["engine"] == cell[0]) & (drops["settled_by"] == cell[1])]
        paired = part[part["paired"]].sort_values("density_kg_m3")
        a.plot(paired["density_kg_m3"], paired[LABEL_COLUMN] * MM_PER_M, CELL_MARKERS.get(cell, "o") + "-",
               color=_colour(cell), ms=3, lw=0.8, label=cell_text(*cell))
        ensembles = part[part["replicate"]].groupby("density_kg_m3")[LABEL_COLUMN].agg(["mean", "std"])
        shift = (k - (len(cells) - 1) / 2) * 0.015 * span
        a.errorbar(ensembles.index + shift, ensembles["mean"] * MM_PER_M, yerr=ensembles["std"] * MM_PER_M,
                   fmt=CELL_MARKERS.get(cell, "o"), mfc="white", color=_colour(cell), ms=4, capsize=2, lw=1)
        costs = part[part["paired"]]
        d.plot(costs["density_kg_m3"], costs["cpu_time_s"], CELL_MARKERS.get(cell, "o"), color=_colour(cell), ms=3,
               label=cell_text(*cell))
    a.set_xlabel(DENSITY_QUANTITY.label)
    a.set_ylabel(LABEL_QUANTITY.label)
    a.set_title("(a) depth: pairs (filled), ensembles (open, $\\pm$1 sd)", fontsize=8)
    a.legend(fontsize=6, frameon=False)
    # (b) one group of bars per quantity, one bar per contrast (hatched: against LIGGGHTS on the
    # same other bed, the engine alone there).
    order = list(dict.fromkeys(pairs["quantity"]))
    keys = ["engine", "settled_by", "against_engine", "against_settled_by"]
    contrasts = list(dict.fromkeys(pairs[keys].itertuples(index=False, name=None)))
    width = 0.8 / max(len(contrasts), 1)
    ratio_axis = b.twinx()
    for k, contrast in enumerate(contrasts):
        cell, against = contrast[:2], contrast[2:]
        part = pairs[(pairs[keys].apply(tuple, axis=1) == contrast)].set_index("quantity").loc[order]
        x = np.arange(len(order)) + (k - (len(contrasts) - 1) / 2) * width
        name = cell_text(*cell) if against == ec.REFERENCE else f"{cell_text(*cell)} $-$ {cell_text(*against)}"
        z = part["z"].to_numpy(float)
        b.bar(x, np.clip(z, -Z_CLIP, Z_CLIP), width * 0.9, color=_colour(cell), alpha=0.8, label=name,
              hatch=None if against == ec.REFERENCE else "///", edgecolor="white")
        # A shift far beyond the chaos (a contact time the bed sets) is clipped and written.
        for xi, zi in zip(x, z):
            if abs(zi) > Z_CLIP:
                b.annotate(f"{zi:.0f}", (xi, np.sign(zi) * Z_CLIP), ha="center", va="bottom" if zi > 0 else "top",
                           fontsize=5, rotation=90)
        ratio_axis.plot(x, part["sd_ratio"], "o", color="black", mfc=_colour(cell), ms=3.5)
    b.axhspan(-Z_BAND, Z_BAND, color="0.85", zorder=0)
    b.axhline(0, color="0.4", lw=0.6)
    b.set_xticks(np.arange(len(order)))
    b.set_xticklabels([f"${quantities[q].symbol}$" for q in order], fontsize=6, rotation=45)
    b.set_ylabel("paired $z$ of the mean difference (bars)")
    ratio_axis.set_ylabel("sd / chaos sd of a difference (dots)", fontsize=7)
    ratio_axis.axhline(1, color="black", lw=0.6, ls=":")
    ratio_axis.set_ylim(bottom=0)
    b.set_title("(b) minus LIGGGHTS on its bed, over the pairs", fontsize=8)
    b.set_ylim(-Z_CLIP * 1.15, Z_CLIP * 1.15)
    b.legend(fontsize=6, frameon=False, loc="lower left")
    forest = predictions[(predictions["train_set"] == ec.CAMPAIGN_SET) & (predictions["model"] == "random_forest")]
    low = min(forest["real_m"].min(), forest["predicted_m"].min()) * MM_PER_M
    high = max(forest["real_m"].max(), forest["predicted_m"].max()) * MM_PER_M
    c.plot([low, high], [low, high], color="0.5", lw=0.8)
    for cell in cells:
        part = forest[(forest["test_engine"] == cell[0]) & (forest["test_settled_by"] == cell[1])]
        c.plot(part["real_m"] * MM_PER_M, part["predicted_m"] * MM_PER_M, CELL_MARKERS.get(cell, "o"),
               color=_colour(cell), ms=3, label=cell_text(*cell))
    c.set_xlabel(f"simulated {LABEL_QUANTITY.label}")
    c.set_ylabel(f"predicted {LABEL_QUANTITY.label}")
    c.set_title("(c) the campaign's Random Forest on each engine", fontsize=8)
    c.legend(fontsize=6, frameon=False)
    d.set_xlabel(DENSITY_QUANTITY.label)
    d.set_ylabel("CPU time per drop (s)")
    d.set_ylim(bottom=0)
    d.set_title("(d) cost of a drop", fontsize=8)
    d.legend(fontsize=6, frameon=False)
    return fig

