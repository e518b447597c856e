"""The movie of a drop from its visual run (simulation/visual.py): every frame of the visual
dump, grains coloured by their speed or by the contact force they carry, the intruder, a clock
and the penetration y_sup - y. MP4 through ffmpeg (Debian's package); a GIF where there is no
ffmpeg. A progress bar on stderr while the frames render.

matplotlib is imported only to render: the workflow reads movie_format when it is parsed.
"""
from __future__ import annotations

import shutil
import sys
import time
from pathlib import Path

import numpy as np

from penetration.analysis import force_network
from penetration.runtime import atomic_path
from penetration.vocabulary import MM_PER_M, MS_PER_S

COLOURINGS = {
    "speed": ("grain speed (mm/s)", "viridis"),
    "force": ("contact force carried by the grain (mN)", "magma"),
}
MN_PER_N = 1e3


def movie_format() -> str:
    """mp4 where ffmpeg is on the PATH, else gif."""
    return "mp4" if shutil.which("ffmpeg") else "gif"


def _colour_values(frame: force_network.Frame, colour_by: str) -> np.ndarray:
    if colour_by == "speed":
        return np.hypot(frame.grains["vx"], frame.grains["vy"]).to_numpy() * MM_PER_M
    return force_network.grain_force_N(frame) * MN_PER_N


def _norm(frames: list[force_network.Frame], colour_by: str):
    """One colour scale for the whole movie: log, from the 5th percentile of the positive values
    of all frames (at most 4 decades below the top) to the largest value of any frame."""
    values = np.concatenate([_colour_values(frame, colour_by) for frame in frames])
    positive = values[values > 0]
    high = float(positive.max()) if positive.size else 1.0
    low = float(np.percentile(positive, 5)) if positive.size else high / 1e3
    from matplotlib import colors

    return colors.LogNorm(vmin=max(low, high / 1e4), vmax=high, clip=True)


class _Progress:
    def __init__(self, total: int, stream=sys.stderr):
        self.total, self.stream, self.start = total, stream, time.perf_counter()

    def show(self, done: int) -> None:
        width = 30
        filled = round(width * done / self.total)
        self.stream.write(f"\rrendering [{'#' * filled}{'.' * (width - filled)}] {done}/{self.total} frames "
                          f"{time.perf_counter() - self.start:.0f} s")
        if done == self.total:
            self.stream.write("\n")
        self.stream.flush()


def render(frames: list[force_network.Frame], y_sup_m: float, box_x_m: float, out: str | Path,
           colour_by: str = "speed", frame_rate_hz: float = 25.0, title: str = "", dpi: int = 100) -> Path:
    """Write the movie of `frames` to `out` (.mp4 or .gif, by its suffix), atomically."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import animation
    from matplotlib.collections import EllipseCollection

    out = Path(out)
    if colour_by not in COLOURINGS:
        raise ValueError(f"colour_by '{colour_by}': one of {sorted(COLOURINGS)}")
    label, cmap = COLOURINGS[colour_by]
    norm = _norm(frames, colour_by)
    top = max(float(frames[0].grains["y"].max() + frames[0].grains["radius"].max()), y_sup_m) + 2e-3
    # Even pixel sizes: the H.264 encoder needs them.
    fig, ax = plt.subplots(figsize=(5.0, 6.4), dpi=dpi)
    ax.set_xlim(0, box_x_m * MM_PER_M)
    ax.set_ylim(0, top * MM_PER_M)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.axhline(y_sup_m * MM_PER_M, color="0.5", lw=0.6, ls="--")
    first = frames[0]
    grain_rows = np.arange(len(first.grains)) != first.intruder
    diameters = 2 * first.grains["radius"].to_numpy() * MM_PER_M
    discs = EllipseCollection(diameters[grain_rows], diameters[grain_rows], np.zeros(grain_rows.sum()), units="xy",
                              offsets=first.grains[["x", "y"]].to_numpy()[grain_rows] * MM_PER_M,
                              offset_transform=ax.transData, cmap=cmap, norm=norm, linewidths=0)
    ax.add_collection(discs)
    intruder = plt.Circle((0, 0), diameters[first.intruder] / 2, color="#b2182b", zorder=3)
    ax.add_patch(intruder)
    fig.colorbar(discs, ax=ax, label=label, shrink=0.8)
    clock = ax.text(0.02, 0.98, "", transform=ax.transAxes, va="top", fontsize=9, family="monospace")
    if title:
        ax.set_title(title, fontsize=9)
    fig.tight_layout()
    suffix = out.suffix.lstrip(".")
    writer = (animation.FFMpegWriter(fps=frame_rate_hz, codec="libx264", extra_args=["-pix_fmt", "yuv420p"])
              if suffix == "mp4" else animation.PillowWriter(fps=frame_rate_hz))
    progress = _Progress(len(frames))
    with atomic_path(out) as tmp:
        target = tmp.with_suffix(f".{suffix}")
        try:
            with writer.saving(fig, str(target), dpi):
                for done, frame in enumerate(frames, start=1):
                    xy = frame.grains[["x", "y"]].to_numpy() * MM_PER_M
                    discs.set_offsets(xy[grain_rows])
                    discs.set_array(_colour_values(frame, colour_by)[grain_rows])
                    intruder.center = tuple(xy[frame.intruder])
                    y = float(frame.grains["y"].iloc[frame.intruder])
                    clock.set_text(f"t     = {frame.time_s * MS_PER_S:6.1f} ms\n"
                                   f"y_sup - y = {(y_sup_m - y) * MM_PER_M:5.1f} mm")
                    writer.grab_frame()
                    progress.show(done)
            target.replace(tmp)
        finally:
            target.unlink(missing_ok=True)
            plt.close(fig)
    return out
