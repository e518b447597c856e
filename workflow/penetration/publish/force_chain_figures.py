"""The force-chain figure: the contact network of the lightest and the heaviest drop at three
instants (line width and colour by force), the network's statistics over time, and the chain
depth at the end of the window against d_pen beside y there (analysis/force_network.py)."""
from __future__ import annotations

from typing import Mapping

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib import colors  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

from penetration.analysis.force_network import INSTANTS  # noqa: E402
from penetration.runtime import read_json  # noqa: E402
from penetration.vocabulary import MM_PER_M, MS_PER_S  # noqa: E402

MN_PER_N = 1e3
INSTANT_TITLES = {"early": "contact + {offset:g} ms", "window_end": "t = {window:g} ms", "deepest": "deepest point"}
DROP_COLOURS = ("#2166ac", "#b2182b")


def _network_panel(ax, table: pd.DataFrame, norm: colors.Normalize, y_sup_mm: float, title: str) -> LineCollection:
    segments = np.stack([table[["x1_m", "y1_m"]].to_numpy(), table[["x2_m", "y2_m"]].to_numpy()], axis=1) * MM_PER_M
    force = table["force_N"].to_numpy() * MN_PER_N
    order = np.argsort(force)  # the strongest drawn last, on top
    lines = LineCollection(segments[order], array=force[order], cmap="inferno_r", norm=norm,
                           linewidths=0.3 + 2.2 * force[order] / norm.vmax)
    ax.add_collection(lines)
    x, y, r = (table[name].iloc[0] * MM_PER_M for name in ("intruder_x_m", "intruder_y_m", "intruder_radius_m"))
    ax.add_patch(plt.Circle((x, y), r, fill=False, color="#2ca02c", lw=1.2))
    ax.axhline(y_sup_mm, color="0.6", lw=0.5, ls="--")
    ax.set_xlim(0, 100)
    ax.set_ylim(0, y_sup_mm + 15)
    ax.set_aspect("equal")
    ax.set_title(f"{title}: {table['time_s'].iloc[0] * MS_PER_S:.0f} ms", fontsize=8)
    ax.tick_params(labelsize=7)
    return lines


def force_chains(inputs: Mapping, params: Mapping):
    summary = read_json(inputs["summary"])
    drops = pd.read_csv(inputs["drops"], dtype={"density_key": str})
    networks = [pd.read_csv(inputs[f"{which}_instants"]) for which in ("light", "heavy")]
    statistics = [pd.read_csv(inputs[f"{which}_statistics"]) for which in ("light", "heavy")]
    light_heavy = [drops.loc[drops["density_key"] == key].iloc[0] for key in (summary["keys"][0], summary["keys"][-1])]
    y_sup_mm = read_json(inputs["bed"])["y_sup_m"] * MM_PER_M
    high = max(float(table["force_N"].max()) for table in networks) * MN_PER_N
    norm = colors.LogNorm(vmin=high / 300, vmax=high, clip=True)
    fig, axes = plt.subplots(3, 3, figsize=(7.2, 8.4), gridspec_kw={"height_ratios": [1, 1, 0.9]})
    titles = {key: text.format(offset=summary["early_offset_s"] * MS_PER_S, window=summary["window_s"] * MS_PER_S)
              for key, text in INSTANT_TITLES.items()}
    lines = None
    for row, (table, drop) in enumerate(zip(networks, light_heavy)):
        for col, instant in enumerate(INSTANTS):
            ax = axes[row, col]
            lines = _network_panel(ax, table[table["instant"] == instant], norm, y_sup_mm, titles[instant])
            if col == 0:
                ax.set_ylabel(f"rho = {drop['density_kg_m3']:.1f} kg/m$^3$\ny (mm)", fontsize=8)
    fig.colorbar(lines, ax=axes[:2, :], shrink=0.6, label="contact force (mN)")
    ax_z, ax_depth, ax_scatter = axes[2]
    ax_top = ax_z.twinx()
    for table, drop, colour in zip(statistics, light_heavy, DROP_COLOURS):
        t_ms = table["time_s"] * MS_PER_S
        label = f"{drop['density_kg_m3']:.1f} kg/m$^3$"
        ax_z.plot(t_ms, table["coordination_number"], color=colour, lw=1, label=label)
        ax_top.plot(t_ms, table["top_decile_force_fraction"], color=colour, lw=0.8, ls=":")
        ax_depth.plot(t_ms, table["chain_depth_m"] * MM_PER_M, color=colour, lw=1, label=label)
    ax_z.set_xlabel("t (ms)", fontsize=8)
    ax_z.set_ylabel("coordination number (solid)", fontsize=8)
    ax_top.set_ylabel("force share of strongest 10 % (dotted)", fontsize=7)
    ax_depth.set_xlabel("t (ms)", fontsize=8)
    ax_depth.set_ylabel("chain depth below intruder (mm)", fontsize=8)
    ax_depth.legend(fontsize=6, loc="lower right")
    for ax in (ax_z, ax_top, ax_depth):
        ax.tick_params(labelsize=7)
    d_pen = drops["penetration_depth_m"] * MM_PER_M
    ax_scatter.scatter(d_pen, drops["chain_depth_at_window_end_m"] * MM_PER_M, s=14, color="#6a3d9a",
                       label=f"chain depth, r = {summary['chain_depth']['pearson_r']:.2f}")
    ax_scatter.scatter(d_pen, (drops["y_at_window_end_m"] - drops["y_at_window_end_m"].mean()) * MM_PER_M, s=14,
                       marker="s", color="#ff7f00",
                       label=f"$y_{{{summary['window_s'] * MS_PER_S:g}}}$ - mean, r = {summary['y_at_window_end']['pearson_r']:.2f}")
    ax_scatter.set_xlabel("$d_{pen}$ (mm)", fontsize=8)
    ax_scatter.set_ylabel(f"at t = {summary['window_s'] * MS_PER_S:g} ms (mm)", fontsize=8)
    ax_scatter.legend(fontsize=6)
    ax_scatter.tick_params(labelsize=7)
    fig.subplots_adjust(hspace=0.35, wspace=0.45)
    return fig, f"force network of {len(drops)} drops"
