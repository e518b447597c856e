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
CHAIN_COLOUR = "#d62728"


def _network_panel(ax, table: pd.DataFrame, norm: colors.Normalize, y_sup_mm: float, title: str) -> LineCollection:
    """Every contact in grey by its force, the chain's on top in red; width by force."""
    segments = np.stack([table[["x1_m", "y1_m"]].to_numpy(), table[["x2_m", "y2_m"]].to_numpy()], axis=1) * MM_PER_M
    force = table["force_N"].to_numpy() * MN_PER_N
    widths = 0.25 + 2.5 * np.clip(force / norm.vmax, 0, 1)
    chain = table["in_chain"].to_numpy(bool)
    lines = LineCollection(segments[~chain], array=force[~chain], cmap="Greys", norm=norm, linewidths=widths[~chain])
    ax.add_collection(lines)
    ax.add_collection(LineCollection(segments[chain], colors=CHAIN_COLOUR, linewidths=widths[chain] + 0.3))
    x, y, r = (table[name].iloc[0] * MM_PER_M for name in ("intruder_x_m", "intruder_y_m", "intruder_radius_m"))
    ax.add_patch(plt.Circle((x, y), r, fill=False, color="#1a9850", lw=1.2))
    ax.axhline(y_sup_mm, color="0.6", lw=0.5, ls="--")
    ax.set_xlim(0, 100)
    ax.set_ylim(0, y_sup_mm + 15)
    ax.set_aspect("equal")
    ax.set_title(f"{title} ({table['time_s'].iloc[0] * MS_PER_S:.0f} ms)", fontsize=8)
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
    window_ms = summary["window_s"] * MS_PER_S
    fig = plt.figure(figsize=(7.4, 8.6))
    grid = fig.add_gridspec(3, 12, height_ratios=[1, 1, 0.8], left=0.08, right=0.88, bottom=0.06, top=0.97,
                            hspace=0.32, wspace=3.2)
    titles = {key: text.format(offset=summary["early_offset_s"] * MS_PER_S, window=window_ms)
              for key, text in INSTANT_TITLES.items()}
    lines = None
    for row, (table, drop) in enumerate(zip(networks, light_heavy)):
        for col, instant in enumerate(INSTANTS):
            ax = fig.add_subplot(grid[row, 4 * col: 4 * col + 4])
            lines = _network_panel(ax, table[table["instant"] == instant], norm, y_sup_mm, titles[instant])
            if col == 0:
                ax.set_ylabel(f"$\\rho$ = {drop['density_kg_m3']:.1f} kg/m$^3$\ny (mm)", fontsize=8)
            ax.set_xlabel("x (mm)", fontsize=7)
    bar = fig.add_axes([0.9, 0.42, 0.015, 0.5])
    fig.colorbar(lines, cax=bar).set_label("contact force (mN); red: the chain", fontsize=8)
    bar.tick_params(labelsize=7)
    panels = [fig.add_subplot(grid[2, 3 * k: 3 * k + 3]) for k in range(4)]
    for table, drop, colour in zip(statistics, light_heavy, DROP_COLOURS):
        t_ms = table["time_s"] * MS_PER_S
        label = f"{drop['density_kg_m3']:.1f} kg/m$^3$"
        panels[0].plot(t_ms, table["coordination_number"], color=colour, lw=0.8, label=label)
        panels[1].plot(t_ms, table["top_decile_force_fraction"], color=colour, lw=0.8)
        panels[2].plot(t_ms, table["chain_depth_m"] * MM_PER_M, ".", color=colour, ms=1.5)
    for ax, ylabel in zip(panels[:3], ("coordination number", "force share, top 10 %", "chain depth (mm)")):
        ax.set_xlabel("t (ms)", fontsize=7)
        ax.set_ylabel(ylabel, fontsize=7)
        ax.axvline(window_ms, color="0.6", lw=0.5, ls=":")
    panels[0].legend(fontsize=6, loc="lower right")
    d_pen = drops["penetration_depth_m"] * MM_PER_M
    scatter = panels[3]
    scatter.scatter(d_pen, drops["chain_depth_at_window_end_m"] * MM_PER_M, s=12, color="#6a3d9a")
    scatter.set_ylabel(f"chain depth at {window_ms:g} ms (mm)", fontsize=7, color="#6a3d9a")
    scatter.set_title(f"r = {summary['chain_depth']['pearson_r']:.2f} (chain), "
                      f"{summary['y_at_window_end']['pearson_r']:.2f} ($y$)", fontsize=7)
    twin = scatter.twinx()
    twin.scatter(d_pen, drops["y_at_window_end_m"] * MM_PER_M, s=12, marker="s", color="#ff7f00")
    twin.set_ylabel(f"$y_{{{window_ms:g}}}$ (mm)", fontsize=7, color="#ff7f00")
    scatter.set_xlabel("$d_{pen}$ (mm)", fontsize=7)
    for ax in (*panels, twin):
        ax.tick_params(labelsize=6)
    return fig, f"force network of {len(drops)} drops"
