"""Impact scaling of a drop-height study: the laws of low-speed impacts into granular beds.

- Penetration depth (Uehara et al., PRL 90, 194301, 2003; Ambroso et al., PRE 71, 051305,
  2005): d = (0.14 / mu) (rho_intr / rho_grain)^(1/2) D^(2/3) H^(1/3), d the depth of the
  intruder's lowest point below the surface and H = h + d the total drop distance (h: the
  release gap). `scaling_fit` fits log d = c + a log(rho_intr / rho_grain) + b log H by least
  squares, with bootstrap intervals over drops; `group_exponents` fits a at each height and b at
  each density alone.
- Stopping time (Ambroso et al., PRE 72, 041305, 2005): t_stop ~ 3 d / v0, t_stop from the
  first contact to the deepest point and v0 the impact speed. `stopping_times`.
- Katsuragi-Durian per height (learning/katsuragi_durian.py): its bed constant ell = k / c is a
  property of the bed and the intruder's size, so the force law says it does not depend on the
  drop height. `kd_bed_constants` fits ell on the drops of each height alone.
SI units; depths positive downward.
"""
from __future__ import annotations

import math
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from penetration.learning import katsuragi_durian as kd
from penetration.vocabulary import DENSITY_COLUMN, LABEL_COLUMN

# The law's exponents of the density ratio and of the drop distance.
UEHARA_EXPONENTS = {"density_ratio": 0.5, "drop_distance": 1.0 / 3.0}
AMBROSO_STOP_RATIO = 3.0
# A drop whose lowest point came within this many intruder diameters of the bottom wall felt
# the wall (the grains below it cannot flow away), not only the bed: left out of every fit. One
# diameter is a conservative margin.
FLOOR_CLEARANCE_DIAMETERS = 1.0
EXPONENT_COLUMNS = ["group", "level", "exponent_of", "n", "exponent", "low", "high", "law"]
STOP_COLUMNS = ["gap_m", "n", "stop_ratio_mean", "stop_ratio_se", "stop_time_mean_s", "impact_speed_mean_m_s"]
KD_COLUMNS = ["gap_m", "n", "ell_m_s2", "low", "high", "trajectory_rmse_m"]


def depth_and_distance(drops: pd.DataFrame, radius_m: float) -> tuple[np.ndarray, np.ndarray]:
    """(d, H): the lowest point's depth below y_sup, d = d_pen + R, and the drop distance H = h + d (m)."""
    d = drops[LABEL_COLUMN].to_numpy(float) + radius_m
    return d, drops["release_gap_m"].to_numpy(float) + d


def _least_squares(columns: Sequence[np.ndarray], y: np.ndarray) -> np.ndarray:
    design = np.column_stack([np.ones_like(y), *columns])
    return np.linalg.lstsq(design, y, rcond=None)[0]


def _interval(samples: np.ndarray, confidence: float) -> tuple[float, float]:
    tail = 100 * (1 - confidence) / 2
    return float(np.percentile(samples, tail)), float(np.percentile(samples, 100 - tail))


def scaling_fit(drops: pd.DataFrame, grain_density_kg_m3: float, radius_m: float, resamples: int, seed: int,
                confidence: float) -> dict:
    """log d = c + a log(rho_intr / rho_grain) + b log H over the drops, with percentile
    bootstrap intervals (drops resampled with replacement) and the fit's R^2."""
    d, distance = depth_and_distance(drops, radius_m)
    ratio = drops[DENSITY_COLUMN].to_numpy(float) / grain_density_kg_m3
    if (d <= 0).any():
        raise ValueError("a drop whose lowest point stays above y_sup has no depth to fit in log")
    x = [np.log(ratio), np.log(distance)]
    y = np.log(d)
    c, a, b = _least_squares(x, y)
    residual = y - (c + a * x[0] + b * x[1])
    rng = np.random.default_rng(seed)
    boot = []
    for _ in range(resamples):
        pick = rng.integers(0, len(y), len(y))
        boot.append(_least_squares([x[0][pick], x[1][pick]], y[pick]))
    boot = np.array(boot)
    a_low, a_high = _interval(boot[:, 1], confidence)
    b_low, b_high = _interval(boot[:, 2], confidence)
    return {
        "n": int(len(y)), "confidence": confidence, "prefactor_m": float(math.exp(c)),
        "density_ratio_exponent": float(a), "density_ratio_low": a_low, "density_ratio_high": a_high,
        "drop_distance_exponent": float(b), "drop_distance_low": b_low, "drop_distance_high": b_high,
        "r2": float(1 - residual.var() / y.var()),
        "law_density_ratio_exponent": UEHARA_EXPONENTS["density_ratio"],
        "law_drop_distance_exponent": UEHARA_EXPONENTS["drop_distance"],
    }


def group_exponents(drops: pd.DataFrame, gap_column: str, grain_density_kg_m3: float, radius_m: float,
                    resamples: int, seed: int, confidence: float) -> pd.DataFrame:
    """The density-ratio exponent at each release gap, and the drop-distance exponent at each density."""
    d, distance = depth_and_distance(drops, radius_m)
    ratio = drops[DENSITY_COLUMN].to_numpy(float) / grain_density_kg_m3
    rng = np.random.default_rng(seed)
    rows = []
    for group, by, x_all, of in (("gap_m", drops[gap_column].to_numpy(float), ratio, "density_ratio"),
                                 (DENSITY_COLUMN, drops[DENSITY_COLUMN].to_numpy(float), distance, "drop_distance")):
        for level in sorted(set(by)):
            inside = by == level
            x, y = np.log(x_all[inside]), np.log(d[inside])
            if len(y) < 3:
                continue
            slope = _least_squares([x], y)[1]
            boot = [_least_squares([x[p]], y[p])[1] for p in (rng.integers(0, len(y), len(y)) for _ in range(resamples))
                    if np.ptp(x[p]) > 0]
            low, high = _interval(np.array(boot), confidence)
            rows.append({"group": group, "level": float(level), "exponent_of": of, "n": int(len(y)),
                         "exponent": float(slope), "low": low, "high": high, "law": UEHARA_EXPONENTS[of]})
    return pd.DataFrame(rows, columns=EXPONENT_COLUMNS)


def stopping_times(drops: pd.DataFrame, gap_column: str, radius_m: float) -> pd.DataFrame:
    """Per release gap: t_stop v0 / d (Ambroso et al.: about 3), with t_stop from the geometric
    contact time to the deepest point, v0 the impact speed and d the lowest point's depth."""
    d, _ = depth_and_distance(drops, radius_m)
    t_stop = drops["time_of_max_penetration_s"].to_numpy(float) - drops["contact_time_geometric_s"].to_numpy(float)
    v0 = drops["impact_speed_m_s"].to_numpy(float)
    frame = pd.DataFrame({"gap_m": drops[gap_column].to_numpy(float), "ratio": t_stop * v0 / d,
                          "t_stop": t_stop, "v0": v0})
    rows = []
    for gap, part in frame.groupby("gap_m"):
        n = len(part)
        rows.append({"gap_m": float(gap), "n": n, "stop_ratio_mean": float(part["ratio"].mean()),
                     "stop_ratio_se": float(part["ratio"].std(ddof=1) / math.sqrt(n)) if n > 1 else math.nan,
                     "stop_time_mean_s": float(part["t_stop"].mean()), "impact_speed_mean_m_s": float(part["v0"].mean())})
    return pd.DataFrame(rows, columns=STOP_COLUMNS)


def kd_bed_constants(drops: pd.DataFrame, gap_column: str, features: pd.DataFrame,
                     trajectories: Mapping[int, pd.DataFrame], windows: kd.Windows, ell_grid_m_s2: Sequence[float],
                     radius_m: float, gravity_m_s2: float, step_s: float, resamples: int, seed: int,
                     confidence: float) -> pd.DataFrame:
    """The Katsuragi-Durian bed constant ell fitted on the drops of each release gap alone.

    features: main-window features indexed by drop_id, and trajectories by drop_id, both seen
    from the same origin (for a height study, from the reference gap, so that every drop's
    window holds its impact). ell is the grid value with the least summed squared depth error
    of the drops' fitted trajectories after the window; its interval comes from resampling the
    drops of the gap (percentiles of the grid values chosen).
    """
    rng = np.random.default_rng(seed)
    rows = []
    for gap, part in drops.groupby(gap_column):
        ids = part["drop_id"].astype(int).tolist()
        y_sup = float(part["bed_y_sup_m"].iloc[0])
        profiles = kd.trajectory_profiles(ids, [trajectories[i] for i in ids], features, y_sup, windows,
                                          ell_grid_m_s2, radius_m, gravity_m_s2, step_s)
        sse = (profiles.assign(sse=profiles["trajectory_rmse_m"] ** 2 * profiles["n_points"])
               .pivot(index="drop_id", columns="ell_m_s2", values="sse"))
        ells = sse.columns.to_numpy(float)
        best = float(ells[int(np.argmin(sse.sum().to_numpy()))])
        boot = [ells[int(np.argmin(sse.iloc[rng.integers(0, len(ids), len(ids))].sum().to_numpy()))]
                for _ in range(resamples)]
        low, high = _interval(np.array(boot), confidence)
        at_best = profiles[np.isclose(profiles["ell_m_s2"], best)]
        rows.append({"gap_m": float(gap), "n": len(ids), "ell_m_s2": best, "low": low, "high": high,
                     "trajectory_rmse_m": float(at_best["trajectory_rmse_m"].median())})
    return pd.DataFrame(rows, columns=KD_COLUMNS)
