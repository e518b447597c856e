"""The figure of the prediction-interval study (results/prediction_intervals/,
learning/prediction_intervals.py): intervals of single drops, their widths beside the chaos of
the drop itself, and their coverage on each set of drops. SI data, mm on the axes."""
from __future__ import annotations

import textwrap
from typing import Mapping

import numpy as np
import pandas as pd

from penetration.learning import prediction_intervals as intervals
from penetration.publish.assessment_figures import DPEN, _mm_axes, _panel_label
from penetration.publish.paper_figures import FULL_WIDTH_IN, MODEL_COLOURS, new_figure, set_axis_scale
from penetration.runtime import read_json
from penetration.vocabulary import (ALL_MODEL_KEYS, DENSITY_QUANTITY, INTERVAL_METHODS, INTERVAL_SETS,
                                    MM_PER_M, model)

COLOURS = {**MODEL_COLOURS, "hist_gradient_boosting": "tab:purple", "gaussian_process": "tab:green",
           "k_nearest_neighbours": "tab:brown"}
MARKERS = {"ridge": "s", "random_forest": "o", "hist_gradient_boosting": "D", "gaussian_process": "^",
           "k_nearest_neighbours": "v"}
LINESTYLES = {"split_conformal": ":", "cv_plus": "-", "native": "--"}
# The headline of panels (a) and (c): the paper's forest with the interval every model has.
HEADLINE_MODEL, HEADLINE_METHOD = "random_forest", "cv_plus"
FLOOR_COLOUR = "0.35"


def prediction_intervals(inputs: Mapping, params: Mapping):
    """Figure-table entry: draw from intervals.csv.gz, coverage.csv, summary.json and the
    replicate statistics of the noise floor."""
    summary = read_json(inputs["summary"])
    statistics = pd.read_csv(inputs["noise_statistics"]) if summary["noise_floor_available"] else None
    fig = interval_figure(pd.read_csv(inputs["intervals"]), pd.read_csv(inputs["coverage"]), summary, statistics)
    return fig, f"prediction-interval figure, {summary['n_test']} test drops"


def interval_figure(table: pd.DataFrame, coverage: pd.DataFrame, summary: Mapping,
                    statistics: pd.DataFrame | None):
    """(a) the headline model's intervals for the test drops and the extrapolation drops against
    rho, beside the real d_pen; (b) the width of every model's interval on the test drops against
    rho, beside the noise floor 2 z sigma(rho); (c) and (d) the coverage of each model's CV+
    interval on each set at the two levels, with its binomial interval."""
    levels = list(summary["settings"]["confidence_levels"])
    high, low = max(levels), min(levels)
    fig = new_figure(FULL_WIDTH_IN, 5.6)
    (ax_drops, ax_width), (ax_cov_high, ax_cov_low) = fig.subplots(2, 2)

    # (a) single drops: the wide interval light, the narrow one dark, the real d_pen on top.
    headline = table[(table["model"] == HEADLINE_MODEL) & (table["method"] == HEADLINE_METHOD)]
    for set_key, colour in (("test", "tab:red"), ("extrapolation_within", "tab:orange"),
                            ("extrapolation_beyond", "tab:orange")):
        rows = headline[headline["set"] == set_key]
        for level, width in ((high, 5.0), (low, 2.2)):
            part = rows[rows["confidence"] == level]
            ax_drops.vlines(part["density_kg_m3"], part["lower_m"], part["upper_m"], color=colour,
                            alpha=0.35 if level == high else 0.9, linewidth=width)
        part = rows[rows["confidence"] == high]
        covered = part["covered"].astype(bool)
        ax_drops.scatter(part["density_kg_m3"][covered], part["real_m"][covered], s=10, color="k", zorder=4)
        ax_drops.scatter(part["density_kg_m3"][~covered], part["real_m"][~covered], s=16, marker="x",
                         color="k", zorder=4)
    threshold = summary["settings"]["train_below_kg_m3"]
    ax_drops.axvline(threshold, color="0.6", linestyle="--", linewidth=0.8)
    ax_drops.plot([], [], color="tab:red", linewidth=4, alpha=0.5, label=f"test drops (trained on {summary['n_train']})")
    ax_drops.plot([], [], color="tab:orange", linewidth=4, alpha=0.5,
                  label=f"extrapolation (trained below {threshold:g})")
    ax_drops.scatter([], [], s=10, color="k", label=f"real {DPEN}")
    ax_drops.scatter([], [], s=16, marker="x", color="k", label=f"outside the {high:.0%} interval")
    ax_drops.set_xlabel(DENSITY_QUANTITY.label)
    ax_drops.set_ylabel(f"{DPEN} (mm)")
    _mm_axes(ax_drops, x=False)
    ax_drops.set_title(f"{model(HEADLINE_MODEL).name}, CV+: {high:.0%} and {low:.0%}", fontsize=8, loc="right")
    ax_drops.legend(loc="upper left", fontsize=6, borderaxespad=0.2)
    _panel_label(ax_drops, "a")

    # (b) widths on the test drops against the chaos: CV+, which every model has, and the
    # models' own (the split conformal widths are in the report's table).
    test = table[(table["set"] == "test") & (table["confidence"] == high) & (table["method"] != "split_conformal")]
    for (name, method), rows in test.groupby(["model", "method"], sort=False):
        rows = rows.sort_values("density_kg_m3")
        ax_width.plot(rows["density_kg_m3"], rows["upper_m"] - rows["lower_m"], color=COLOURS[name],
                      linestyle=LINESTYLES[method], linewidth=1.0, marker=MARKERS[name], markersize=2.5)
    if statistics is not None:
        rho = np.linspace(test["density_kg_m3"].min(), test["density_kg_m3"].max(), 200)
        ax_width.fill_between(rho, 0, intervals.noise_floor_width_m(rho, high, statistics), color=FLOOR_COLOUR,
                              alpha=0.2, linewidth=0, label=f"chaos of the drop: $2z\\sigma(\\rho)$")
    else:
        ax_width.text(0.02, 0.95, "no replicate drops: no noise floor", transform=ax_width.transAxes,
                      color="tab:red", va="top", fontsize=7)
    for name in dict.fromkeys(test["model"]):
        ax_width.plot([], [], color=COLOURS[name], marker=MARKERS[name], markersize=3, label=model(name).name)
    for method in INTERVAL_METHODS:
        if method.key in set(test["method"]):
            ax_width.plot([], [], color="0.3", linestyle=LINESTYLES[method.key], label=method.name)
    # Headroom for the legend above the lines.
    ax_width.set_ylim(0, 1.6 * float((test["upper_m"] - test["lower_m"]).max()))
    ax_width.set_xlabel(DENSITY_QUANTITY.label)
    ax_width.set_ylabel(f"width of the {high:.0%} interval (mm)")
    _mm_axes(ax_width, x=False)
    ax_width.legend(loc="upper left", fontsize=5.5, ncol=3, borderaxespad=0.2)
    _panel_label(ax_width, "b")

    # (c), (d) coverage per set.
    sets = [s for s in INTERVAL_SETS if s.key in set(coverage["set"])]
    models_shown = [m for m in ALL_MODEL_KEYS if m in set(coverage["model"])]
    for ax, level, letter in ((ax_cov_high, high, "c"), (ax_cov_low, low, "d")):
        ax.axhline(level, color="0.4", linestyle="--", linewidth=0.9, label=f"nominal {level:.0%}")
        for k, name in enumerate(models_shown):
            offset = (k - (len(models_shown) - 1) / 2) * 0.13
            rows = coverage[(coverage["model"] == name) & (coverage["method"] == HEADLINE_METHOD)
                            & np.isclose(coverage["confidence"], level)].set_index("set")
            for j, drop_set in enumerate(sets):
                if drop_set.key not in rows.index:
                    continue
                row = rows.loc[drop_set.key]
                ax.errorbar([j + offset], [row["coverage"]],
                            yerr=[[row["coverage"] - row["coverage_low"]], [row["coverage_high"] - row["coverage"]]],
                            fmt=MARKERS[name], color=COLOURS[name], markersize=3.5, capsize=2, linewidth=0.8)
        # Upright and wrapped short: rotated, the wrapped names of neighbouring sets overlapped.
        ax.set_xticks(range(len(sets)), [textwrap.fill(s.name, 9, break_long_words=False) for s in sets], fontsize=5)
        ax.set_ylim(-0.03, 1.03)
        ax.set_ylabel(f"coverage of the {level:.0%} CV+ interval (%)")
        set_axis_scale(ax.yaxis, 100.0)
        # The models' markers and colours are those of (b).
        ax.legend(loc="lower left", fontsize=5.5, borderaxespad=0.2)
        _panel_label(ax, letter)
    return fig
