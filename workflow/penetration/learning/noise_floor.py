"""The noise floor of a chaotic campaign: the best score any model could reach.

The drops are chaotic: shifting the release point by ~1 um moves d_pen by millimetres
(the replicate drops of studies/noise_floor.yaml, at a few densities, the release point shifted
by up to 1.25 um). A model that sees only the early window cannot know
where inside that scatter a drop ends up, so the within-density variance of the label,
sigma^2(rho), is an error no model can remove (unless the features themselves follow the
scatter; :func:`noise_floor` reports the within-density correlation of each feature with the
label, which checks that). From the replicate members of one setting:

* per density: n, mean and sample sd of the label and of each feature;
* pooled sd of the label, sqrt(sum (n_j - 1) s_j^2 / sum (n_j - 1)), with a chi-square
  interval (Wilson-Hilferty quantiles, df = sum (n_j - 1));
* sigma^2(rho) interpolated linearly in rho between the ensemble densities (constant beyond
  the outermost ones), averaged over the drops of the dataset or of the test set:
  RMSE_floor = sqrt(mean_i sigma^2(rho_i)), and R^2_max = 1 - mean_i sigma^2(rho_i) / Var(d_pen)
  with Var the population variance of the label over the same drops (the R^2 definition's
  denominator), i.e. the expected R^2 of the ideal model whose only error is the noise.

A second, independent reference needs no replicates: the *density oracle*, a cubic polynomial
of d_pen in rho fitted and scored out of fold (repeated K-fold). It knows what the models are
denied (rho), yet its out-of-fold error still contains the chaos. SI units throughout.
"""
from __future__ import annotations

import math
from statistics import NormalDist
from typing import Sequence

import numpy as np
import pandas as pd

from penetration.vocabulary import DENSITY_COLUMN, FEATURE_COLUMNS, LABEL_COLUMN

QUANTITIES = [LABEL_COLUMN, *FEATURE_COLUMNS]
MEMBER_COLUMNS = ["setting", DENSITY_COLUMN, "x0_offset_m", *QUANTITIES]
ORACLE_DEGREE = 3
STATISTICS_COLUMNS = [DENSITY_COLUMN, "quantity", "n", "mean", "sd"]


def reference_members(members: pd.DataFrame, setting: str) -> pd.DataFrame:
    """The members of one setting (e.g. 'timestep_s-1e-06'), checked for the columns used."""
    missing = [c for c in MEMBER_COLUMNS if c not in members.columns]
    if missing:
        raise ValueError(f"members table lacks columns {missing}")
    chosen = members[members["setting"].astype(str) == str(setting)]
    if chosen.empty:
        raise ValueError(f"no members of setting {setting!r}; settings present: "
                         f"{sorted(members['setting'].astype(str).unique())}")
    return chosen.reset_index(drop=True)


def within_density_statistics(members: pd.DataFrame) -> pd.DataFrame:
    """Per density and quantity: n, mean, sample sd (ddof=1; NaN for a single member)."""
    rows = []
    for density, group in members.groupby(DENSITY_COLUMN, sort=True):
        for quantity in QUANTITIES:
            values = group[quantity].to_numpy(float)
            rows.append({DENSITY_COLUMN: float(density), "quantity": quantity, "n": len(values),
                         "mean": float(values.mean()),
                         "sd": float(values.std(ddof=1)) if len(values) > 1 else math.nan})
    return pd.DataFrame(rows, columns=STATISTICS_COLUMNS)


def pooled_sd(statistics: pd.DataFrame, quantity: str = LABEL_COLUMN) -> tuple[float, int]:
    """Pooled within-density sd of one quantity and its degrees of freedom sum (n_j - 1)."""
    rows = statistics[(statistics["quantity"] == quantity) & (statistics["n"] > 1)]
    df = int((rows["n"] - 1).sum())
    if df == 0:
        return math.nan, 0
    return float(math.sqrt(((rows["n"] - 1) * rows["sd"] ** 2).sum() / df)), df


def chi_square_quantile(p: float, df: int) -> float:
    """Wilson-Hilferty approximation of the chi-square quantile (relative error < 1 % for
    df >= 3 in the tails used here)."""
    z = NormalDist().inv_cdf(p)
    h = 2.0 / (9.0 * df)
    return df * (1.0 - h + z * math.sqrt(h)) ** 3


def variance_interval_factors(df: int, confidence: float) -> tuple[float, float]:
    """(low, high) factors on a variance estimate with df degrees of freedom: the
    chi-square confidence interval of sigma^2 is [s^2 * low, s^2 * high]."""
    if df < 1:
        return math.nan, math.nan
    tail = (1.0 - confidence) / 2.0
    return df / chi_square_quantile(1.0 - tail, df), df / chi_square_quantile(tail, df)


def noise_variance_at(densities_kg_m3, statistics: pd.DataFrame,
                      quantity: str = LABEL_COLUMN) -> np.ndarray:
    """sigma^2(rho): the within-density variances interpolated linearly in rho (constant
    beyond the outermost ensemble densities)."""
    rows = statistics[(statistics["quantity"] == quantity) & (statistics["n"] > 1)]
    rows = rows.sort_values(DENSITY_COLUMN)
    if rows.empty:
        raise ValueError(f"no density with two or more members for {quantity}")
    return np.interp(np.asarray(densities_kg_m3, float), rows[DENSITY_COLUMN].to_numpy(float),
                     rows["sd"].to_numpy(float) ** 2)


def ceiling(labels_m, densities_kg_m3, statistics: pd.DataFrame, factors: tuple[float, float]
            ) -> dict[str, float]:
    """RMSE floor and R^2 ceiling over one set of drops, with the interval of both from the
    variance factors (a larger noise variance gives the lower R^2 bound)."""
    labels = np.asarray(labels_m, float)
    variance = float(np.mean(noise_variance_at(densities_kg_m3, statistics)))
    total = float(np.var(labels))
    low_f, high_f = factors
    return {
        "n_drops": int(len(labels)),
        "label_variance_m2": total,
        "noise_variance_m2": variance,
        "rmse_floor_m": math.sqrt(variance),
        "rmse_floor_low_m": math.sqrt(variance * low_f),
        "rmse_floor_high_m": math.sqrt(variance * high_f),
        "r2_max": 1.0 - variance / total if total > 0 else math.nan,
        "r2_max_low": 1.0 - variance * high_f / total if total > 0 else math.nan,
        "r2_max_high": 1.0 - variance * low_f / total if total > 0 else math.nan,
    }


def within_correlations(members: pd.DataFrame) -> dict[str, float]:
    """Pooled within-density Pearson r of each feature with the label: deviations from each
    density's mean, pooled over densities. Near 0: the features do not follow the scatter."""
    centred = members.copy()
    for column in QUANTITIES:
        centred[column] = centred[column] - centred.groupby(DENSITY_COLUMN)[column].transform(
            "mean")
    label = centred[LABEL_COLUMN].to_numpy(float)
    out = {}
    for column in FEATURE_COLUMNS:
        values = centred[column].to_numpy(float)
        denominator = math.sqrt(float(np.sum(values**2) * np.sum(label**2)))
        out[column] = float(np.sum(values * label) / denominator) if denominator > 0 else math.nan
    return out


def density_oracle(table: pd.DataFrame, splits: Sequence[tuple], degree: int = ORACLE_DEGREE
                   ) -> dict[str, float]:
    """Out-of-fold scores of d_pen ~ polynomial(rho): per split the polynomial is fitted on
    the training drops (numpy least squares on the centred, scaled density) and scored on
    the test drops; R^2 and RMSE pooled per repeat, then averaged over the repeats."""
    by_repeat: dict[int, list[tuple[np.ndarray, np.ndarray]]] = {}
    for repeat, _fold, train_ids, test_ids in splits:
        train, test = table.loc[train_ids], table.loc[test_ids]
        rho = train[DENSITY_COLUMN].to_numpy(float)
        centre, scale = rho.mean(), rho.std() or 1.0
        coefficients = np.polyfit((rho - centre) / scale, train[LABEL_COLUMN].to_numpy(float),
                                  min(degree, len(train) - 1))
        predicted = np.polyval(coefficients, (test[DENSITY_COLUMN].to_numpy(float) - centre)
                               / scale)
        by_repeat.setdefault(repeat, []).append((test[LABEL_COLUMN].to_numpy(float), predicted))
    r2, rmse = [], []
    for parts in by_repeat.values():
        real = np.concatenate([p[0] for p in parts])
        predicted = np.concatenate([p[1] for p in parts])
        sse = float(np.sum((predicted - real) ** 2))
        r2.append(1.0 - sse / float(np.sum((real - real.mean()) ** 2)))
        rmse.append(math.sqrt(sse / len(real)))
    return {"degree": int(degree), "repeats": len(by_repeat), "r2": float(np.mean(r2)),
            "rmse_m": float(np.mean(rmse)), "r2_min": float(np.min(r2)),
            "r2_max": float(np.max(r2))}


def noise_floor(members: pd.DataFrame | None, setting: str, table: pd.DataFrame,
                test_ids: Sequence[int], splits: Sequence[tuple], confidence: float,
                source: str | None = None) -> tuple[dict, pd.DataFrame]:
    """The noise floor of the dataset ``table`` (indexed by drop_id: density, label, features)
    and of its test drops, from the ensemble ``members`` (None: not available), plus the
    density oracle on ``splits`` (evaluation.kfold_splits). Returns (summary dict, per-density
    statistics table)."""
    oracle = density_oracle(table, splits)
    summary: dict = {"available": members is not None, "source": source, "setting": setting,
                     "confidence": float(confidence), "density_oracle": oracle}
    if members is None:
        summary["reason"] = "no replicate drops (beyond.noise_floor.members_csv)"
        return summary, pd.DataFrame(columns=STATISTICS_COLUMNS)
    chosen = reference_members(members, setting)
    statistics = within_density_statistics(chosen)
    sd, df = pooled_sd(statistics)
    factors = variance_interval_factors(df, confidence)
    test = table.loc[list(test_ids)]
    label_stats = statistics[statistics["quantity"] == LABEL_COLUMN]
    summary.update({
        "n_members": int(len(chosen)),
        "densities_kg_m3": [float(d) for d in label_stats[DENSITY_COLUMN]],
        "members_per_density": [int(n) for n in label_stats["n"]],
        "x0_offsets_m": sorted(float(x) for x in chosen["x0_offset_m"].unique()),
        "label_sd_m": {f"{d:g}": float(s) for d, s in zip(label_stats[DENSITY_COLUMN],
                                                          label_stats["sd"])},
        "label_mean_m": {f"{d:g}": float(m) for d, m in zip(label_stats[DENSITY_COLUMN],
                                                            label_stats["mean"])},
        "pooled_label_sd_m": sd,
        "pooled_label_sd_low_m": sd * math.sqrt(factors[0]),
        "pooled_label_sd_high_m": sd * math.sqrt(factors[1]),
        "pooled_df": df,
        "dataset": ceiling(table[LABEL_COLUMN], table[DENSITY_COLUMN], statistics, factors),
        "test": ceiling(test[LABEL_COLUMN], test[DENSITY_COLUMN], statistics, factors),
        "features": {
            column: {"pooled_within_sd": pooled_sd(statistics, column)[0],
                     "dataset_sd": float(table[column].std(ddof=1)),
                     "ratio": pooled_sd(statistics, column)[0] / float(table[column].std(ddof=1))}
            for column in FEATURE_COLUMNS},
        "within_density_r_with_label": within_correlations(chosen),
    })
    return summary, statistics


def read_members(path) -> pd.DataFrame:
    return pd.read_csv(path)

