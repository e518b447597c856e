"""Figures of the reproduction: the shared style, reading the artifacts, one function per figure.

Everything is handled in SI units; only the axes show mm, ms or %: `set_axis_scale` installs a
tick formatter that multiplies the SI value by a power of ten, so data, limits and annotations
stay in metres and seconds. Each figure function returns a matplotlib Figure that
`save_figure` writes atomically as PDF and PNG; the scripts in workflow/scripts/ only read the
artifacts, call one function and save.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Sequence

import matplotlib

matplotlib.use("Agg")  # figures are only ever written to files, also on headless cluster nodes

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib import colors, ticker  # noqa: E402
from matplotlib.cm import ScalarMappable  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Circle, Patch  # noqa: E402

from penetration.runtime import atomic_path, read_csv  # noqa: E402
from penetration.vocabulary import (DENSITY_COLUMN, DENSITY_QUANTITY, FEATURE_COLUMNS,  # noqa: E402
                                    LABEL_COLUMN, LABEL_QUANTITY, MM_PER_M, MODEL_NAMES, MS_PER_S,
                                    PERCENT, RELATIVE_ERROR_BAND, Quantity)
MODEL_COLOURS = {"ridge": "tab:blue", "random_forest": "tab:red"}
SPLIT_COLOURS = {"train": "tab:blue", "test": "tab:orange"}  # the paper's Fig. 5 colours
CONTACT_COLOUR = "tab:red"
WINDOW_COLOUR = "0.45"

# Full text width of the report (A4, 2.2 cm margins) and a single-panel width, in inches.
FULL_WIDTH_IN = 6.5
SINGLE_WIDTH_IN = 4.2

STYLE = {
    "font.size": 9,
    "axes.labelsize": 9,
    "axes.titlesize": 9,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "legend.fontsize": 8,
    "legend.frameon": False,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "savefig.dpi": 150,
    "pdf.fonttype": 42,  # embed TrueType, so text in the PDF stays text
    "axes.unicode_minus": True,
}


def apply_style() -> None:
    plt.rcParams.update(STYLE)


# ------------------------------------------------------------------------- quantities and axes

def number_text(value: float, decimals: int) -> str:
    """Fixed-point text with a true minus sign, never "-0.00"; "n/a" for NaN."""
    if not np.isfinite(value):
        return "n/a"
    text = f"{value:.{decimals}f}"
    if float(text) == 0.0:
        text = text.lstrip("-")
    return text.replace("-", "\N{MINUS SIGN}")


def _ms_text(time_s: float) -> str:
    return f"{time_s * MS_PER_S:.4g}"


class ScaledFormatter(ticker.Formatter):
    """Tick labels of SI values shown in another unit: label = value * scale.

    Uses the fewest decimals that show every tick exactly, and a true minus sign.
    """

    def __init__(self, scale: float):
        self.scale = scale

    def format_ticks(self, values):
        scaled = [v * self.scale for v in values]
        decimals = 0
        while decimals < 6 and any(abs(round(v, decimals) - v) > 1e-6 * max(1.0, abs(v))
                                   for v in scaled):
            decimals += 1
        return [number_text(v, decimals) for v in scaled]

    def __call__(self, value, pos=None):
        return self.format_ticks([value])[0]


def set_axis_scale(axis, scale: float) -> None:
    """Show an axis holding SI values in the display unit (e.g. scale=1e3 for mm or ms)."""
    if scale != 1.0:
        axis.set_major_formatter(ScaledFormatter(scale))


def set_quantity_axis(axis, quantity: Quantity) -> None:
    set_axis_scale(axis, quantity.scale)
    axis.set_label_text(quantity.label)


def density_colour_scale(densities: Iterable[float]) -> tuple[colors.Colormap, colors.Normalize]:
    """Colour map and norm for colouring drops by rho_intr (viridis without its palest yellow)."""
    values = np.asarray(list(densities), dtype=float)
    base = plt.get_cmap("viridis")
    cmap = colors.LinearSegmentedColormap.from_list("rho", base(np.linspace(0.0, 0.92, 256)))
    low, high = float(np.nanmin(values)), float(np.nanmax(values))
    if high <= low:
        low, high = low - 0.5, high + 0.5
    return cmap, colors.Normalize(low, high)


def add_density_colorbar(fig: Figure, axes, cmap, norm, **kwargs):
    mappable = ScalarMappable(norm=norm, cmap=cmap)
    colorbar = fig.colorbar(mappable, ax=axes, **kwargs)
    colorbar.set_label(DENSITY_QUANTITY.label)
    return colorbar


def save_figure(fig: Figure, pdf_path: str | Path, png_path: str | Path, dpi: int = 150) -> None:
    """Write the figure as PDF and PNG; each file appears only once completely written."""
    for path, file_format in ((pdf_path, "pdf"), (png_path, "png")):
        # The PDF carries no creation date, so a rerun gives the same bytes.
        metadata = {"CreationDate": None} if file_format == "pdf" else {}
        with atomic_path(path) as tmp:
            fig.savefig(tmp, format=file_format, dpi=dpi, metadata=metadata)
    plt.close(fig)


def annotate_free_corner(ax, x: np.ndarray, y: np.ndarray, text: str, **kwargs) -> None:
    """Write `text` in the axes corner that covers the fewest data points."""
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    u = (np.asarray(x, dtype=float) - x0) / (x1 - x0)
    v = (np.asarray(y, dtype=float) - y0) / (y1 - y0)
    corners = {  # (u, v, ha, va) of the text anchor; the text covers about 0.45 x 0.22
        "upper right": (0.97, 0.95, "right", "top"),
        "upper left": (0.03, 0.95, "left", "top"),
        "lower right": (0.97, 0.05, "right", "bottom"),
        "lower left": (0.03, 0.05, "left", "bottom"),
    }

    def covered(corner):
        cu, cv, ha, va = corners[corner]
        in_u = u >= cu - 0.45 if ha == "right" else u <= cu + 0.45
        in_v = v >= cv - 0.22 if va == "top" else v <= cv + 0.22
        return int(np.sum(in_u & in_v))

    best = min(corners, key=covered)  # dict order breaks ties: upper right first
    cu, cv, ha, va = corners[best]
    ax.text(cu, cv, text, transform=ax.transAxes, ha=ha, va=va, **kwargs)


def new_figure(width_in: float, height_in: float) -> Figure:
    apply_style()
    return plt.figure(figsize=(width_in, height_in), layout="constrained")


# ------------------------------------------------------------------------- reading artifacts

def read_snapshot(path: str | Path) -> pd.DataFrame:
    """A drop's bed snapshot, checked against the drop's integrity record."""
    return read_csv(path)


def read_trajectory(path: str | Path) -> pd.DataFrame:
    return pd.read_csv(path)


def mean_contact_time_s(drops: pd.DataFrame, kind: str = "geometric") -> float:
    """Mean contact time over all drops (the paper's 26.16 ms is over all 100 drops)."""
    return float(drops[f"contact_time_{kind}_s"].dropna().mean())


# ------------------------------------------------------------------------------- 1 schematic

def schematic_figure(snapshot_50ms: pd.DataFrame, snapshot_final: pd.DataFrame,
                     y_sup_m: float, box_x_m: float, density_kg_m3: float,
                     trajectory: pd.DataFrame | None = None,
                     snapshot_time_s: float = 0.05) -> Figure:
    """The bed (final snapshot) with the intruder at t = 50 ms (dotted) and at maximum depth.

    Maximum depth is the trajectory's lowest row (the final snapshot if no trajectory is given);
    the bed drawn is the final one, the state closest to that moment.
    """
    grains = snapshot_final[snapshot_final["type"] == 1]
    early = snapshot_50ms[snapshot_50ms["type"] == 2].iloc[0]
    radius = float(early["radius_m"])
    if trajectory is not None:
        lowest = trajectory.loc[trajectory["y_m"].idxmin()]
        deepest_x, deepest_y = float(lowest["x_m"]), float(lowest["y_m"])
    else:
        final = snapshot_final[snapshot_final["type"] == 2].iloc[0]
        deepest_x, deepest_y = float(final["x_m"]), float(final["y_m"])
    y_50 = float(early["y_m"])
    d_pen = y_sup_m - deepest_y

    top = max(y_sup_m, y_50 + radius) + 0.012 * box_x_m / 0.1
    fig = new_figure(SINGLE_WIDTH_IN, SINGLE_WIDTH_IN * (top / box_x_m) * 0.86)
    ax = fig.add_subplot()
    discs = [Circle((x, y), r) for x, y, r in
             grains[["x_m", "y_m", "radius_m"]].itertuples(index=False)]
    ax.add_collection(PatchCollection(discs, facecolor="0.86", edgecolor="0.55", linewidth=0.25))
    ax.add_patch(Circle((deepest_x, deepest_y), radius, facecolor=(0.84, 0.15, 0.16, 0.35),
                        edgecolor="tab:red", linewidth=1.6, zorder=4))
    ax.add_patch(Circle((float(early["x_m"]), y_50), radius, fill=False, edgecolor="tab:red",
                        linestyle=":", linewidth=1.6, zorder=5))
    ax.axhline(y_sup_m, color="k", linestyle="--", linewidth=0.8, zorder=6)
    ax.text(0.01 * box_x_m, y_sup_m, r"$y_{\mathrm{sup}}$", va="bottom", ha="left", zorder=6)

    def double_arrow(x, y_from, y_to, colour):
        ax.annotate("", xy=(x, y_to), xytext=(x, y_from), zorder=7,
                    arrowprops=dict(arrowstyle="<->", color=colour, linewidth=1.4,
                                    shrinkA=0, shrinkB=0))

    y50_x = float(early["x_m"]) - radius - 0.12 * box_x_m
    double_arrow(y50_x, 0.0, y_50, "tab:green")
    ax.plot([y50_x, float(early["x_m"])], [y_50, y_50], color="tab:green", linewidth=0.8,
            linestyle=":", zorder=7)
    ax.text(y50_x - 0.01 * box_x_m, 0.5 * y_50,
            f"$y_{{{_ms_text(snapshot_time_s)}\\,\\mathrm{{ms}}}}$ = {y_50 * MM_PER_M:.1f} mm",
            color="tab:green", rotation=90, ha="right", va="center", zorder=7,
            bbox=dict(facecolor="white", edgecolor="none", alpha=0.8, pad=1.0))
    pen_x = deepest_x + radius + 0.12 * box_x_m
    double_arrow(pen_x, y_sup_m, deepest_y, "tab:purple")
    ax.plot([deepest_x, pen_x], [deepest_y, deepest_y], color="tab:purple", linewidth=0.8,
            linestyle=":", zorder=7)
    ax.text(pen_x + 0.012 * box_x_m, deepest_y - 0.02 * box_x_m,
            f"$d_{{\\mathrm{{pen}}}}$ = {d_pen * MM_PER_M:.1f} mm", color="tab:purple",
            ha="left", va="top", zorder=7,
            bbox=dict(facecolor="white", edgecolor="none", alpha=0.8, pad=1.0))

    ax.set_xlim(0, box_x_m)
    ax.set_ylim(0, top)
    ax.set_aspect("equal")
    set_axis_scale(ax.xaxis, MM_PER_M)
    set_axis_scale(ax.yaxis, MM_PER_M)
    ax.set_xlabel("$x$ (mm)")
    ax.set_ylabel("$y$ (mm)")
    ax.set_title(rf"$\rho_{{\mathrm{{intr}}}}$ = {density_kg_m3:.1f} kg/m$^3$")
    fig.legend(handles=[
        Line2D([], [], color="tab:red", linestyle=":", linewidth=1.6,
               label=f"intruder at {_ms_text(snapshot_time_s)} ms"),
        Patch(facecolor=(0.84, 0.15, 0.16, 0.35), edgecolor="tab:red",
              label="intruder at maximum depth"),
    ], loc="outside lower center", ncol=2, handlelength=1.5, columnspacing=1.2)
    return fig


# ----------------------------------------------------------------------------- 2 correlation

def correlation_figure(table: pd.DataFrame, quantities: dict[str, Quantity]) -> Figure:
    """Pearson r among the six features, the label and rho (rho is not a model input)."""
    columns = FEATURE_COLUMNS + [LABEL_COLUMN, DENSITY_COLUMN]
    matrix = table[columns].corr(method="pearson").to_numpy()
    names = [f"${quantities[c].symbol}$" for c in FEATURE_COLUMNS]
    names += [f"${LABEL_QUANTITY.symbol}$", f"${DENSITY_QUANTITY.symbol}$\n(not an input)"]

    fig = new_figure(SINGLE_WIDTH_IN + 0.9, SINGLE_WIDTH_IN + 0.3)
    ax = fig.add_subplot()
    image = ax.imshow(matrix, cmap="RdBu_r", vmin=-1, vmax=1)
    n = len(columns)
    for i in range(n):
        for j in range(n):
            value = matrix[i, j]
            ax.text(j, i, number_text(value, 2), ha="center", va="center", fontsize=7,
                    color="white" if np.isfinite(value) and abs(value) > 0.5 else "black")
    # Lines separate the model inputs from the label and the reference density.
    for edge in (len(FEATURE_COLUMNS) - 0.5, len(FEATURE_COLUMNS) + 0.5):
        ax.axhline(edge, color="k", linewidth=1.2)
        ax.axvline(edge, color="k", linewidth=1.2)
    ax.set_xticks(range(n), names, rotation=45, ha="right", rotation_mode="anchor")
    ax.set_yticks(range(n), names)
    for label in (ax.get_xticklabels()[-1], ax.get_yticklabels()[-1]):
        label.set_color("0.35")
    ax.tick_params(length=0)
    for spine in ax.spines.values():
        spine.set_visible(False)
    fig.colorbar(image, ax=ax, shrink=0.8, label="Pearson $r$")
    return fig


# ------------------------------------------------------------------- 3 features vs label

def features_vs_penetration_figure(table: pd.DataFrame, quantities: dict[str, Quantity]
                                   ) -> Figure:
    """Each feature against the maximum penetration, coloured by rho, Pearson r in the corner."""
    cmap, norm = density_colour_scale(table[DENSITY_COLUMN])
    fig = new_figure(FULL_WIDTH_IN, 4.3)
    axes = fig.subplots(2, 3, sharex=True)
    for ax, column in zip(axes.flat, FEATURE_COLUMNS):
        ax.scatter(table[LABEL_COLUMN], table[column], c=table[DENSITY_COLUMN], cmap=cmap,
                   norm=norm, s=14, edgecolors="none")
        set_quantity_axis(ax.yaxis, quantities[column])
        r = table[[LABEL_COLUMN, column]].corr().iloc[0, 1]
        annotate_free_corner(ax, table[LABEL_COLUMN], table[column],
                             f"$r$ = {number_text(r, 3)}")
    for ax in axes[-1]:
        set_quantity_axis(ax.xaxis, LABEL_QUANTITY)
    add_density_colorbar(fig, axes, cmap, norm, shrink=0.9, aspect=30)
    return fig


# ---------------------------------------------------------------------- 4 predicted vs real

def predicted_vs_real_figure(predictions: pd.DataFrame, metrics: dict) -> Figure:
    """Predicted vs real d_pen, train and test, for Ridge and Random Forest, with y = x."""
    models = [m for m in ("ridge", "random_forest") if m in set(predictions["model"])]
    values = predictions[["real_m", "predicted_m"]].to_numpy()
    low, high = float(values.min()), float(values.max())
    pad = 0.05 * (high - low)
    limits = (max(0.0, low - pad) if low >= 0 else low - pad, high + pad)

    fig = new_figure(FULL_WIDTH_IN, 3.3)
    axes = np.atleast_1d(fig.subplots(1, len(models), sharex=True, sharey=True))
    for ax, model in zip(axes, models):
        rows = predictions[predictions["model"] == model]
        scores = metrics["models"][model]
        ax.plot(limits, limits, color="k", linewidth=0.8, label="$y = x$", zorder=1)
        for split, size in (("train", 14), ("test", 26)):
            part = rows[rows["split"] == split]
            r2 = scores[f"{split}_r2"]
            ax.scatter(part["real_m"], part["predicted_m"], s=size, color=SPLIT_COLOURS[split],
                       edgecolors="white", linewidths=0.4, zorder=2 if split == "train" else 3,
                       label=f"{split} ($n$ = {len(part)}, $R^2$ = {number_text(r2, 3)})")
        ax.set_xlim(limits)
        ax.set_ylim(limits)
        ax.set_aspect("equal")
        ax.set_title(MODEL_NAMES[model])
        set_axis_scale(ax.xaxis, MM_PER_M)
        set_axis_scale(ax.yaxis, MM_PER_M)
        ax.set_xlabel(r"real $d_{\mathrm{pen}}$ (mm)")
        ax.legend(loc="upper left", handletextpad=0.3)
    axes[0].set_ylabel(r"predicted $d_{\mathrm{pen}}$ (mm)")
    return fig


# ---------------------------------------------------------------------------- 5 residuals

def within_band(normalised_residual: pd.Series, band: float = RELATIVE_ERROR_BAND) -> np.ndarray:
    return np.abs(normalised_residual.to_numpy()) <= band


def residuals_figure(predictions: pd.DataFrame, model: str = "random_forest",
                     band: float = RELATIVE_ERROR_BAND) -> Figure:
    """(predicted - real) / real of one model on the test drops, with the ±band strip."""
    rows = predictions[(predictions["model"] == model) & (predictions["split"] == "test")]
    inside = within_band(rows["normalised_residual"], band)
    fig = new_figure(SINGLE_WIDTH_IN + 0.6, 3.0)
    ax = fig.add_subplot()
    ax.axhspan(-band, band, color="gold", alpha=0.35, linewidth=0,
               label=f"$\\pm${band * PERCENT:.0f} % band")
    ax.axhline(0.0, color="k", linewidth=0.7)
    ax.scatter(rows["real_m"][inside], rows["normalised_residual"][inside], s=24,
               color="tab:red", edgecolors="white", linewidths=0.4, zorder=3, label="inside")
    ax.scatter(rows["real_m"][~inside], rows["normalised_residual"][~inside], s=24,
               facecolors="white", edgecolors="tab:red", linewidths=1.0, zorder=3,
               label="outside")
    extent = max(2.2 * band, 1.15 * float(np.abs(rows["normalised_residual"]).max()))
    ax.set_ylim(-extent, extent)
    set_axis_scale(ax.yaxis, PERCENT)
    set_axis_scale(ax.xaxis, MM_PER_M)
    ax.set_xlabel(r"real $d_{\mathrm{pen}}$ (mm)")
    ax.set_ylabel("(predicted $-$ real) / real (%)")
    # The share inside the band is the figure's message: in the title, where no point hides it.
    ax.set_title(f"{MODEL_NAMES.get(model, model)}, test set: {int(inside.sum())} of {len(rows)} "
                 f"drops ({inside.mean() * PERCENT:.0f} %) within $\\pm${band * PERCENT:.0f} %")
    fig.legend(loc="outside lower center", ncol=3, handletextpad=0.3, columnspacing=1.2)
    return fig


# ------------------------------------------------------------------------- 6 distributions

def gaussian_kde_curve(values: np.ndarray, grid: np.ndarray) -> np.ndarray | None:
    """Gaussian kernel density (Scott's bandwidth) on `grid`; None if the values do not vary."""
    from scipy.stats import gaussian_kde

    values = values[np.isfinite(values)]
    if len(values) < 3 or np.ptp(values) <= 1e-12 * max(1.0, float(np.abs(values).max())):
        return None
    return gaussian_kde(values)(grid)


def distributions_figure(table: pd.DataFrame, quantities: dict[str, Quantity]) -> Figure:
    """Histogram (counts) and KDE (scaled to counts) of the six features, the label and rho."""
    panels = [(c, quantities[c], "tab:blue") for c in FEATURE_COLUMNS]
    panels += [(LABEL_COLUMN, LABEL_QUANTITY, "tab:purple"),
               (DENSITY_COLUMN, DENSITY_QUANTITY, "0.5")]
    fig = new_figure(FULL_WIDTH_IN, 3.9)
    axes = fig.subplots(2, 4)
    n_bins = int(np.clip(math.ceil(math.sqrt(len(table))) + 2, 5, 16))
    for ax, (column, quantity, colour) in zip(axes.flat, panels):
        values = table[column].to_numpy(dtype=float)
        counts, edges, _ = ax.hist(values, bins=n_bins, color=colour, alpha=0.45,
                                   edgecolor="white", linewidth=0.5)
        span = edges[-1] - edges[0]
        grid = np.linspace(edges[0] - 0.1 * span, edges[-1] + 0.1 * span, 300)
        density = gaussian_kde_curve(values, grid)
        if density is not None:
            ax.plot(grid, density * len(values) * (edges[1] - edges[0]), color=colour,
                    linewidth=1.4)
        set_quantity_axis(ax.xaxis, quantity)
        ax.xaxis.set_major_locator(ticker.MaxNLocator(3))
        ax.yaxis.set_major_locator(ticker.MaxNLocator(4, integer=True))
        ax.set_ylim(0, None)
    axes[1, 3].set_title("reference, not an input", fontsize=8, color="0.35")
    for row in axes:
        row[0].set_ylabel("drops")
    return fig


# ---------------------------------------------------------------------------- 7 window sweep

def window_sweep_figure(sweep: pd.DataFrame, contact_time_s: float, main_window_s: float,
                        r2_floor: float = -1.0) -> Figure:
    """Test R^2 of both models against T_MAX, mean contact time and the main window marked.

    Values below `r2_floor` (no skill at all) are drawn on the floor as open triangles so the
    informative range stays readable.
    """
    fig = new_figure(SINGLE_WIDTH_IN + 0.6, 3.0)
    ax = fig.add_subplot()
    lowest = float(sweep["test_r2"].min()) if np.isfinite(sweep["test_r2"]).any() else 0.0
    bottom = max(r2_floor, min(-0.1, lowest - 0.05))
    for model, marker in (("ridge", "o"), ("random_forest", "s")):
        rows = sweep[sweep["model"] == model].sort_values("window_s")
        if rows.empty:
            continue
        shown = rows["test_r2"].clip(lower=bottom)
        ax.plot(rows["window_s"], shown, marker=marker, markersize=4.5, linewidth=1.2,
                color=MODEL_COLOURS[model], label=MODEL_NAMES[model])
        clipped = rows["test_r2"] < bottom
        ax.scatter(rows["window_s"][clipped], shown[clipped], marker="v", s=40,
                   facecolors="white", edgecolors=MODEL_COLOURS[model], zorder=4)
    ax.axvline(contact_time_s, color=CONTACT_COLOUR, linestyle=":", linewidth=1.3,
               label=f"mean contact time ({contact_time_s * MS_PER_S:.1f} ms)")
    ax.axvline(main_window_s, color=WINDOW_COLOUR, linestyle="--", linewidth=1.1,
               label=f"window of this report ({main_window_s * MS_PER_S:.0f} ms)")
    ax.axhline(0.0, color="k", linewidth=0.5)
    ax.set_ylim(bottom, 1.04)
    ax.set_xlim(0, float(sweep["window_s"].max()) * 1.05)
    set_axis_scale(ax.xaxis, MS_PER_S)
    ax.set_xlabel(r"window $T_{\mathrm{MAX}}$ (ms)")
    ax.set_ylabel("test $R^2$")
    if not np.isfinite(sweep["test_r2"]).any():
        ax.text(0.5, 0.55, "test $R^2$ undefined (fewer than two test drops)",
                transform=ax.transAxes, ha="center", color="0.35")
    ax.legend(loc="lower right", frameon=True, facecolor="white", edgecolor="none",
              framealpha=0.9)
    return fig


# ----------------------------------------------------------------------------- 8 trajectories

@dataclass
class DropTrajectory:
    density_kg_m3: float
    included: bool
    trajectory: pd.DataFrame


def trajectories_figure(drops: Sequence[DropTrajectory], y_sup_m: float, contact_time_s: float,
                        window_s: float) -> Figure:
    """y(t) of every drop coloured by rho: whole drop (left) and the early window (right).

    Capped drops (not used by the models) are dashed; the time axis of the left panel ends
    with the longest drop the models use.
    """
    cmap, norm = density_colour_scale([d.density_kg_m3 for d in drops])
    fig = new_figure(FULL_WIDTH_IN, 3.2)
    whole, early = fig.subplots(1, 2, width_ratios=[1.6, 1.0])
    used = [d for d in drops if d.included] or list(drops)
    t_end = max(float(d.trajectory["time_s"].iloc[-1]) for d in used)
    t_zoom = 1.6 * window_s
    zoom_low = np.inf
    for drop in sorted(drops, key=lambda d: d.density_kg_m3):
        t, y = drop.trajectory["time_s"], drop.trajectory["y_m"]
        style = dict(color=cmap(norm(drop.density_kg_m3)), linewidth=0.8,
                     linestyle="-" if drop.included else "--", alpha=0.9)
        whole.plot(t, y, **style)
        early.plot(t, y, **style)
        zoom_low = min(zoom_low, float(y[t <= t_zoom].min()))
    y_top = max(float(d.trajectory["y_m"].max()) for d in drops)
    for ax in (whole, early):
        ax.axvspan(0, window_s, color="0.9", zorder=0, linewidth=0)
        ax.axvline(window_s, color=WINDOW_COLOUR, linestyle="--", linewidth=1.0)
        ax.axvline(contact_time_s, color=CONTACT_COLOUR, linestyle=":", linewidth=1.3)
        ax.axhline(y_sup_m, color="k", linestyle="-.", linewidth=0.8)
        set_axis_scale(ax.xaxis, MS_PER_S)
        set_axis_scale(ax.yaxis, MM_PER_M)
        ax.set_xlabel("$t$ (ms)")
    shown_low = min(float(d.trajectory["y_m"][d.trajectory["time_s"] <= t_end].min())
                    for d in drops)
    whole.set_xlim(0, t_end)
    whole.set_ylim(shown_low - 0.05 * (y_top - shown_low), y_top + 0.05 * (y_top - shown_low))
    early.set_xlim(0, t_zoom)
    early.set_ylim(zoom_low - 0.1 * (y_top - zoom_low), y_top + 0.1 * (y_top - zoom_low))
    whole.set_ylabel("intruder centre $y$ (mm)")
    early.set_title("first {:.0f} ms".format(t_zoom * MS_PER_S))
    handles = [
        Line2D([], [], color=CONTACT_COLOUR, linestyle=":", linewidth=1.3,
               label=f"mean contact ({contact_time_s * MS_PER_S:.1f} ms)"),
        Patch(facecolor="0.9", edgecolor=WINDOW_COLOUR, linestyle="--",
              label=f"early window (0–{window_s * MS_PER_S:.0f} ms)"),
        Line2D([], [], color="k", linestyle="-.", linewidth=0.8,
               label=r"bed surface $y_{\mathrm{sup}}$"),
    ]
    if any(not d.included for d in drops):
        handles.append(Line2D([], [], color="0.4", linestyle="--", linewidth=0.8,
                              label="capped drop (excluded)"))
    add_density_colorbar(fig, [whole, early], cmap, norm, shrink=0.9, aspect=25)
    # Four entries do not fit one row of the text width: two rows of two.
    fig.legend(handles=handles, loc="outside lower center",
               ncol=len(handles) if len(handles) < 4 else 2,
               handlelength=1.8, columnspacing=1.2)
    return fig


# ---------------------------------------------------------------------- appendix: drop costs

def drop_costs_figure(costs: pd.DataFrame) -> Figure:
    """Wall time of every drop job against its density (left) and its simulated time (right,
    with the job's CPU time as open circles: wall time also counts waiting for a shared core).

    Colour is the stop time (blocks run x block time), so the two panels together show that the
    cost follows the simulated time and the simulated time follows the density.
    """
    fig = new_figure(FULL_WIDTH_IN, 2.9)
    by_density, by_time = fig.subplots(1, 2)
    stop_times = np.sort(costs["physical_time_s"].unique())
    cmap = plt.get_cmap("plasma")
    for index, stop_time in enumerate(stop_times):
        rows = costs[costs["physical_time_s"] == stop_time]
        colour = cmap(index / max(len(stop_times) - 1, 1) * 0.78)  # plasma's end is too pale
        label = f"{stop_time * MS_PER_S:.0f} ms ({len(rows)})"
        by_density.scatter(rows["density_kg_m3"], rows["job_wall_time_s"], s=14, color=colour, label=label)
        by_time.scatter(rows["physical_time_s"], rows["job_wall_time_s"], s=14, color=colour)
        by_time.scatter(rows["physical_time_s"], rows["cpu_time_s"], s=14, marker="o",
                        facecolors="none", edgecolors=colour, linewidths=0.8)
    capped = costs[costs["stop_reason"] == "capped"]
    if not capped.empty:
        by_density.scatter(capped["density_kg_m3"], capped["job_wall_time_s"], s=40, marker="x",
                           color="k", label="capped")
    simulated = costs["physical_time_s"].to_numpy()
    wall = costs["job_wall_time_s"].to_numpy()
    per_second = float(np.sum(wall * simulated) / np.sum(simulated**2))  # fit through the origin
    grid = np.linspace(0, simulated.max() * 1.05, 2)
    by_time.plot(grid, per_second * grid, color="0.4", linewidth=1,
                 label=f"{per_second:.0f} s of wall time per simulated s")
    by_density.set_xlabel(DENSITY_QUANTITY.label)
    by_density.set_ylabel("drop job wall time (s)")
    by_density.legend(title="stop time (drops)", loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=3,
                      fontsize=7, title_fontsize=7, columnspacing=0.8, handletextpad=0.2)
    set_axis_scale(by_time.xaxis, MS_PER_S)
    by_time.set_xlabel("simulated time (ms)")
    by_time.set_ylabel("drop job time (s)")
    by_time.set_xlim(0, simulated.max() * 1.05)
    by_time.set_ylim(0, wall.max() * 1.08)
    by_time.scatter([], [], s=14, color="0.4", label="wall time")
    by_time.scatter([], [], s=14, facecolors="none", edgecolors="0.4", label="CPU time")
    by_time.legend(loc="upper left")
    return fig
