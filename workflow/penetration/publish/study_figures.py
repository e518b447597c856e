"""The figures of a study: the levels and the cells figures for every study, and the
impact-scaling figure.

cells_figure: per quantity, each cell (a combination of levels, its drops the replicates)
against the intruder density, one line per combination of the other factors' levels.

levels_figure: one row per factor, one panel per quantity (the label and the six features of
the main window): the mean at each level with its standard error (bars) and the spread of the
drops (sd, shaded); where the chaos floor is known, a grey band of +-1 chaos sd around the
factor's first level shows what a micrometre shift of the release point does to one drop.
"""
from __future__ import annotations

import textwrap
from typing import Mapping, Sequence

import numpy as np
import pandas as pd
from matplotlib import colormaps, ticker
from matplotlib.figure import Figure

from penetration.learning.impact_scaling import AMBROSO_STOP_RATIO, UEHARA_EXPONENTS, depth_and_distance
from penetration.learning.study_comparison import QUANTITIES, typed_levels
from penetration.publish import paper_figures as paper
from penetration.publish.study_report import display_level
from penetration.vocabulary import (DENSITY_COLUMN, DENSITY_QUANTITY, LABEL_COLUMN, LABEL_QUANTITY, LEVEL_PREFIX,
                                    MM_PER_M, feature_quantities)

PANEL_HEIGHT_IN = 1.45


def _level_axis(axis, levels: np.ndarray, scale: float) -> None:
    """Levels spanning a decade or more on a log axis."""
    if len(levels) and levels.min() > 0 and levels.max() / levels.min() >= 10:
        axis.set_xscale("log")
        log_ticks(axis.xaxis, scale)


def log_ticks(axis, scale: float = 1.0) -> None:
    """Ticks of a log axis at 1, 2, 5 x 10^k, labelled in the display unit (value * scale) as
    plain numbers; no minor labels (they would crowd a short decade)."""
    axis.set_major_locator(ticker.LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    axis.set_major_formatter(ticker.FuncFormatter(lambda value, _: f"{value * scale:g}"))
    axis.set_minor_formatter(ticker.NullFormatter())


# Named levels are wrapped to this many characters a line under their ticks; a row title line
# longer than ROW_TITLE_CHARACTERS at fontsize 8 would not fit its row, so it is set smaller.
NAME_TICK_CHARACTERS = 9
ROW_TITLE_CHARACTERS = 22


def _row_title(title: str) -> str:
    """A row's title, "label (config key)", on two lines: on one, a key like
    simulation.drop_timestep_s runs past its row of panels into the next row's title."""
    return title.replace(" (", "\n(", 1)


def levels_figure(levels: pd.DataFrame, factors: Sequence[Mapping], floor: Mapping[str, float],
                  window_s: float, early_fraction, late_fraction, origin: str) -> Figure:
    """factors: (label, key, quantity-free axis title) of the study, in key order."""
    paper.apply_style()
    quantities = {LABEL_COLUMN: LABEL_QUANTITY, **feature_quantities(window_s, early_fraction, late_fraction)}
    rows = typed_levels(levels[levels["window_origin"] == origin])
    fig = paper.new_figure(paper.FULL_WIDTH_IN * 1.35, PANEL_HEIGHT_IN * len(factors) + 0.5)
    axes = fig.subplots(len(factors), len(QUANTITIES), squeeze=False)
    for i, factor in enumerate(factors):
        part = rows[rows["factor"] == factor["label"]]
        for j, column in enumerate(QUANTITIES):
            ax, data = axes[i, j], part[part["quantity"] == column].sort_values("level")
            named = any(isinstance(v, (str, bool)) for v in data["level"])
            # Named levels (a key with named choices) side by side at 0, 1, ...
            x = np.arange(len(data), dtype=float) if named else data["level"].to_numpy(float)
            mean, se, sd = (data[c].to_numpy(float) for c in ("mean", "se", "sd"))
            ax.fill_between(x, mean - sd, mean + sd, color="tab:blue", alpha=0.15, lw=0)
            ax.errorbar(x, mean, yerr=se, fmt="o-", ms=3, lw=1, color="tab:blue", capsize=2)
            if column in floor and len(x):
                ax.axhspan(mean[0] - floor[column], mean[0] + floor[column], color="0.6", alpha=0.25, lw=0)
            paper.set_axis_scale(ax.yaxis, quantities[column].scale)
            if i == 0:
                ax.set_title(f"${quantities[column].symbol}$ ({quantities[column].unit})", fontsize=8)
            if j == 0:
                title = _row_title(factor["title"])
                longest = max(len(line) for line in title.splitlines())
                ax.set_ylabel(title, fontsize=8 if longest <= ROW_TITLE_CHARACTERS else 6)
            if named:
                ax.set_xticks(x, ["\n".join(textwrap.wrap(display_level(v, factor["key"]), NAME_TICK_CHARACTERS))
                                  for v in data["level"]])
                ax.set_xlim(-0.5, len(x) - 0.5)
            elif factor["key"].endswith("_m"):  # a length: shown in mm
                paper.set_axis_scale(ax.xaxis, MM_PER_M)
            if not named:
                _level_axis(ax, x, MM_PER_M if factor["key"].endswith("_m") else 1.0)
            ax.tick_params(labelsize=6)
    fig.align_ylabels(axes[:, 0])
    fig.supxlabel("level of the factor (row)", fontsize=8)
    return fig


# More series than this in a cells figure are drawn alike, without a legend (e.g. 30 beds).
MAX_LABELLED_SERIES = 10
# Characters of legend text (fontsize 7) across the cells figure's width.
LEGEND_CHARACTERS = 150


def cells_figure(cells: pd.DataFrame, factors: Sequence[Mapping], density_label: str, window_s: float,
                 early_fraction, late_fraction, origin: str) -> Figure:
    """One panel per quantity: each cell's mean against the intruder density, with its standard
    error (bars) and its replicates' spread (+-1 sd, shaded), one line per combination of the
    other factors' levels. factors: (label, key, title) of the factors that name a series."""
    paper.apply_style()
    quantities = {LABEL_COLUMN: LABEL_QUANTITY, **feature_quantities(window_s, early_fraction, late_fraction)}
    rows = cells[cells["window_origin"] == origin]
    density = f"{LEVEL_PREFIX}{density_label}"
    series_columns = [f"{LEVEL_PREFIX}{f['label']}" for f in factors if f["label"] != density_label]
    series = (list(rows.groupby(series_columns, sort=True)) if series_columns else [((), rows)])
    labelled = len(series) <= MAX_LABELLED_SERIES
    colours = colormaps["viridis"](np.linspace(0.0, 0.85, len(series))) if labelled else ["tab:blue"] * len(series)
    span = float(rows[density].max() - rows[density].min()) or 1.0
    fig = paper.new_figure(paper.FULL_WIDTH_IN * 1.35, 2.4)
    axes = fig.subplots(1, len(QUANTITIES), squeeze=False)[0]
    for k, ((levels, part), colour) in enumerate(zip(series, colours)):
        levels = levels if isinstance(levels, tuple) else (levels,)
        name = ", ".join(f"{f['label']} {display_level(v, f['key'])}"
                         for f, v in zip([f for f in factors if f["label"] != density_label], levels))
        # Series side by side at each density, so that their bars do not hide each other.
        shift = (k - (len(series) - 1) / 2) * 0.012 * span if labelled else 0.0
        for ax, column in zip(axes, QUANTITIES):
            data = part[part["quantity"] == column].sort_values(density)
            x = data[density].to_numpy(float) + shift
            mean, se, sd = (data[c].to_numpy(float) for c in ("mean", "se", "sd"))
            ax.fill_between(x, mean - sd, mean + sd, color=colour, alpha=0.12, lw=0)
            ax.errorbar(x, mean, yerr=np.nan_to_num(se), fmt="o-", ms=3, lw=1, color=colour, capsize=2,
                        label=name if (labelled and name and column == LABEL_COLUMN) else None)
    for ax, column in zip(axes, QUANTITIES):
        paper.set_axis_scale(ax.yaxis, quantities[column].scale)
        ax.set_title(f"${quantities[column].symbol}$ ({quantities[column].unit})", fontsize=8)
        ax.tick_params(labelsize=6)
    fig.supxlabel(rf"${DENSITY_QUANTITY.symbol}$ ({DENSITY_QUANTITY.unit})", fontsize=8)
    if labelled and series_columns:
        # As many columns as the longest name leaves room for across the figure.
        longest = max(len(label) for label in axes[0].get_legend_handles_labels()[1])
        columns = max(1, min(len(series), LEGEND_CHARACTERS // (longest + 6)))
        fig.legend(loc="outside upper center", ncol=columns, fontsize=7, frameon=False)
    return fig


def scaling_figure(drops: pd.DataFrame, gap_column: str, fit: Mapping, stopping: pd.DataFrame,
                   bed_constants: pd.DataFrame, campaign_kd: Mapping | None) -> Figure:
    """(a) d / (rho_intr / rho_grain)^a against H, (b) d / H^b against rho_intr / rho_grain, log
    axes (a, b: the fitted exponents), with the fitted law and Uehara's exponents; (c) t_stop v0 / d per gap against Ambroso's 3; (d) the
    Katsuragi-Durian bed constant fitted per gap, with the campaign's (campaign_kd: its
    beyond/kd/fit.json) as a line. Drops stopped by the bottom wall are open."""
    paper.apply_style()
    radius, grain = fit["intruder_radius_m"], fit["grain_density_kg_m3"]
    # Log axes: a drop whose lowest point stayed above the surface has no depth to show.
    drops = drops[drops["penetration_depth_m"] + radius > 0]
    d, distance = depth_and_distance(drops, radius)
    ratio = drops[DENSITY_COLUMN].to_numpy(float) / grain
    free = drops["floor_clearance_m"].to_numpy(float) >= fit["floor_clearance_limit_m"]
    gaps = drops[gap_column].to_numpy(float)
    cmap, norm = paper.density_colour_scale(drops[DENSITY_COLUMN])
    gap_levels = sorted(set(gaps))
    gap_colours = dict(zip(gap_levels, colormaps["plasma"](np.linspace(0.0, 0.8, len(gap_levels)))))
    fig = paper.new_figure(paper.FULL_WIDTH_IN, 5.2)
    (a, b), (c, e) = fig.subplots(2, 2)
    a_fit, b_fit = fit["density_ratio_exponent"], fit["drop_distance_exponent"]
    # Each panel divides out the other variable's fitted power, so the drops collapse onto the
    # fitted line if the law holds; Uehara's slope through the same point for comparison.
    for ax, x, y, colour_of, fitted_exponent, law_exponent in (
            (a, distance, d / ratio**a_fit, lambda k: cmap(norm(drops[DENSITY_COLUMN].iloc[k])), b_fit,
             UEHARA_EXPONENTS["drop_distance"]),
            (b, ratio, d / distance**b_fit, lambda k: gap_colours[gaps[k]], a_fit,
             UEHARA_EXPONENTS["density_ratio"])):
        for k in range(len(d)):
            ax.scatter(x[k], y[k], s=16, facecolors=colour_of(k) if free[k] else "none", edgecolors=colour_of(k), lw=0.8)
        grid = np.geomspace(x.min(), x.max(), 20)
        x0, y0 = np.exp(np.log(x[free]).mean()), np.exp(np.log(y[free]).mean())
        ax.plot(grid, y0 * (grid / x0) ** fitted_exponent, "k-", lw=1, label=f"fit: slope {fitted_exponent:.2f}")
        ax.plot(grid, y0 * (grid / x0) ** law_exponent, "k--", lw=1, label=f"Uehara: slope {law_exponent:.2g}")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.legend(loc="upper left", fontsize=7)
    log_ticks(a.yaxis, MM_PER_M)
    a.set_ylabel(rf"$d\,/\,(\rho_{{\mathrm{{intr}}}}/\rho_{{\mathrm{{grain}}}})^{{{a_fit:.2f}}}$ (mm)")
    b.set_ylabel(rf"$d\,/\,(H/1\,\mathrm{{m}})^{{{b_fit:.2f}}}$ (m)")
    log_ticks(b.yaxis)
    a.set_xlabel(r"$H = h + d$ (mm)")
    log_ticks(a.xaxis, MM_PER_M)
    log_ticks(b.xaxis)
    b.set_xlabel(r"$\rho_{\mathrm{intr}} / \rho_{\mathrm{grain}}$")
    for gap, colour in gap_colours.items():
        b.scatter([], [], s=16, color=colour, label=f"h = {gap * MM_PER_M:g} mm")
    b.legend(loc="upper left", fontsize=7)
    paper.add_density_colorbar(fig, a, cmap, norm, fraction=0.05, pad=0.02)
    c.errorbar(stopping["impact_speed_mean_m_s"], stopping["stop_ratio_mean"], yerr=stopping["stop_ratio_se"],
               fmt="o-", ms=4, color="tab:blue", capsize=2)
    c.axhline(AMBROSO_STOP_RATIO, color="k", ls="--", lw=1, label="Ambroso et al.: 3")
    c.set_xlabel(r"impact speed $v_0$ (m/s)")
    c.set_ylabel(r"$t_{\mathrm{stop}} v_0 / d$")
    c.legend(loc="best", fontsize=7)
    e.errorbar(bed_constants["gap_m"], bed_constants["ell_m_s2"],
               yerr=[bed_constants["ell_m_s2"] - bed_constants["low"], bed_constants["high"] - bed_constants["ell_m_s2"]],
               fmt="o", ms=4, color="tab:red", capsize=2, label="fitted per gap")
    if campaign_kd is not None:
        e.axhline(campaign_kd["ell_m_s2"], color="k", ls=":", lw=1,
                  label=f"campaign ({campaign_kd['n_train']} training drops)")
    e.set_xscale("log")
    log_ticks(e.xaxis, MM_PER_M)
    e.set_xlabel("release gap $h$ (mm)")
    e.set_ylabel(r"KD bed constant $\ell = k/c$ (m/s$^2$)")
    e.legend(loc="best", fontsize=7)
    for ax, letter in zip((a, b, c, e), "abcd"):
        ax.set_title(f"({letter})", loc="left", fontsize=9)
    return fig
