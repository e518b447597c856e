"""One comparison for every study: per factor level, the ensemble and the models.

- `level_statistics`: for each factor and each of its levels, the number of drops, the mean of
  the label and of each feature with its standard error, their spread (sd), and the level's
  difference from the factor's first level as a z-score against the chaos floor: the spread
  that replicate drops differing only by a micrometre shift of the release point show
  (learning/noise_floor.py). |z| < 2 is a difference the chaos of one drop can make.
- `cell_statistics`: the same per cell, a combination of every factor's level, whose drops
  differ only by the release shift (replicates): their mean, standard error and spread;
  `cell_differences` compares each cell with the cell that has one factor at its first level and
  the others alike, as an ensemble comparison (z of the means against their combined standard
  errors, the ratio of the spreads) and against the chaos floor; `pooled_spread` pools the
  spread within the cells (the chaos floor a study of replicates measures).
- `model_scores`: the paper's models (Ridge, Random Forest on the six features) under the
  paper's protocol (the seeded 80/20 split), and level-wise: for each factor but the density,
  trained on the drops of every other level and tested on one (leave one level out), and
  trained on one level and tested on all others (transfer from one level). Both for each window
  origin (study_dataset.py).
- `paired_differences`: for a study with twins, each drop minus its twin (the same drop with the
  twinned factors at the base config's value), per quantity: mean, standard error, a percentile
  bootstrap interval over the pairs, the spread, and the mean against the chaos floor (a
  difference of two chaotic drops scatters by sqrt(2) chaos sd).
- `twin_scores`: for a study with twins, the paper's models scored on the study's drops and on
  their twins with the same repeated K-fold folds over the pairs and the campaign's tuned
  hyperparameters (learning/bed_comparison.py, which the independent-bed campaign introduced):
  the score difference drop minus twin over the repeats and with a paired bootstrap interval.

A study's figures (publish/study_figures.py) and its report (publish/study_report.py) read these tables.
"""
from __future__ import annotations

import math
import re
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from penetration.learning import bed_comparison
from penetration.learning.models import error_scores, hyperparameter_grids, split_drop_ids, tune, window_table
from penetration.vocabulary import DROP_COLUMNS, FEATURE_COLUMNS, LABEL_COLUMN, LEVEL_PREFIX, MODEL_KEYS, WINDOW_ORIGINS

QUANTITIES = (LABEL_COLUMN, *FEATURE_COLUMNS)
# A cell's statistics also give its contact times (the calibration's measure), which depend on
# the bed and the release point, not on the window.
CONTACT_TIME_COLUMNS = tuple(c.name for c in DROP_COLUMNS if c.name.startswith("contact_time_"))
CELL_QUANTITIES = (*QUANTITIES, *CONTACT_TIME_COLUMNS)
LEVEL_COLUMNS = ["window_origin", "factor", "level", "quantity", "n", "mean", "se", "sd", "difference", "z_chaos"]
TWIN_COLUMNS = ["window_origin", "quantity", "n", "mean", "se", "low", "high", "sd", "chaos_sd", "z_chaos"]
CELL_COLUMNS = ["window_origin", "cell", "quantity", "n", "mean", "sd", "se"]
CELL_DIFFERENCE_COLUMNS = ["window_origin", "factor", "level", "reference_level", "cell", "reference_cell", "quantity",
                           "n", "n_reference", "mean", "mean_reference", "difference", "z", "sd_ratio", "means_agree",
                           "spreads_alike", "z_chaos"]
POOLED_COLUMNS = ["window_origin", "quantity", "cells", "drops", "df", "pooled_sd"]
# Two ensembles agree in mean when z <= Z_LIMIT (two combined standard errors), and in spread
# when sd / sd_reference lies within [1 / SPREAD_RATIO_LIMIT, SPREAD_RATIO_LIMIT]: with five
# members the sample sd is itself uncertain by ~35 %, so a tighter band would flag noise.
Z_LIMIT = 2.0
SPREAD_RATIO_LIMIT = 3.0
SCORE_COLUMNS = ["window_origin", "protocol", "factor", "level", "model", "n_train", "n_test", "cv_r2_mean",
                 "test_r2", "test_mae_m", "test_rmse_m"]
# At least this many training drops for a grid search with the config's CV folds.
MIN_TRAIN_PER_FOLD = 2


def chaos_floor(noise_floor: Mapping | None) -> dict[str, float]:
    """Within-ensemble sd of the label and of each feature (SI units) from noise_floor.json;
    empty when no replicate drops were run."""
    if not noise_floor or not noise_floor.get("available"):
        return {}
    floor = {LABEL_COLUMN: float(noise_floor["pooled_label_sd_m"])}
    for column, values in noise_floor.get("features", {}).items():
        floor[column] = float(values["pooled_within_sd"])
    return floor


def factor_labels(drops: pd.DataFrame) -> list[str]:
    """The study's factor labels, from its level_<label> columns, in key order."""
    return [c.removeprefix(LEVEL_PREFIX) for c in drops.columns if c.startswith(LEVEL_PREFIX)]


def cell_key(study_key: str) -> str:
    """The cell of a drop: its key without the release shift ("rho_10.000__dx_-1um" -> "rho_10.000")."""
    return re.sub(r"__dx_-?[0-9.]+um$", "", study_key)


def study_table(drops: pd.DataFrame, features: pd.DataFrame, window_s: float, origin: str) -> pd.DataFrame:
    """Included drops with their features of one window and origin, the label, the levels and
    the cell."""
    if origin not in WINDOW_ORIGINS:
        raise ValueError(f"unknown window origin {origin!r}; expected one of {sorted(WINDOW_ORIGINS)}")
    rows = features[features["window_origin"] == origin]
    levels = [f"{LEVEL_PREFIX}{label}" for label in factor_labels(drops)]
    # A drop in the study only as another's twin is no level's drop.
    own = drops[~drops["twin_only"].astype(bool)] if "twin_only" in drops else drops
    usable = own[own["drop_id"].isin(rows["drop_id"])]
    table = window_table(usable, rows, window_s)
    table = table.merge(drops[["drop_id", "study_key", *CONTACT_TIME_COLUMNS, *levels]], on="drop_id",
                        validate="one_to_one")
    return table.assign(cell=table["study_key"].map(cell_key))


def as_level(value):
    """A factor level as a number (float), as the name it is for a key with named choices
    (liggghts.hooke_constants), or true or false; a long table read back from CSV holds all of
    them as text."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, str):
        if value in ("True", "False"):  # a true-or-false level as pandas writes it
            return value == "True"
        try:
            return float(value)
        except ValueError:
            return value
    return float(value)


def typed_levels(frame: pd.DataFrame, columns=("level", "reference_level")) -> pd.DataFrame:
    """The frame with its level columns as_level (numbers, names), e.g. after read_csv of a
    table that mixes a named factor's levels with numbers."""
    present = [c for c in columns if c in frame and not pd.api.types.is_numeric_dtype(frame[c])]
    return frame.assign(**{c: frame[c].map(as_level).astype(object) for c in present}) if present else frame


def level_statistics(table: pd.DataFrame, factors: Sequence[str], floor: Mapping[str, float],
                     origin: str) -> pd.DataFrame:
    """Rows of LEVEL_COLUMNS for every factor, level and quantity of one window origin."""
    rows = []
    for factor in factors:
        column = f"{LEVEL_PREFIX}{factor}"
        levels = sorted(table[column].unique())
        reference = table[table[column] == levels[0]]
        for level in levels:
            part = table[table[column] == level]
            for quantity in QUANTITIES:
                values = part[quantity].to_numpy(float)
                n = len(values)
                sd = float(np.std(values, ddof=1)) if n > 1 else math.nan
                difference = float(values.mean() - reference[quantity].mean())
                chaos = floor.get(quantity)
                z = (difference / (chaos * math.sqrt(1 / n + 1 / len(reference)))
                     if chaos and level != levels[0] else math.nan)
                rows.append({"window_origin": origin, "factor": factor, "level": as_level(level), "quantity": quantity,
                             "n": n, "mean": float(values.mean()), "se": sd / math.sqrt(n) if n > 1 else math.nan,
                             "sd": sd, "difference": difference, "z_chaos": z})
    return pd.DataFrame(rows, columns=LEVEL_COLUMNS)


def _summary(values: np.ndarray) -> dict:
    n = len(values)
    sd = float(np.std(values, ddof=1)) if n > 1 else math.nan
    return {"n": n, "mean": float(values.mean()), "sd": sd, "se": sd / math.sqrt(n) if n > 1 else math.nan}


def cell_statistics(table: pd.DataFrame, factors: Sequence[str], origin: str) -> pd.DataFrame:
    """Rows of CELL_COLUMNS plus one level_<label> column per factor: each cell's drops (the
    replicates of one combination of levels), per quantity of CELL_QUANTITIES the table has, in
    the table's order of cells."""
    levels = [f"{LEVEL_PREFIX}{factor}" for factor in factors]
    rows = []
    for cell, part in table.groupby("cell", sort=False):
        for quantity in (q for q in CELL_QUANTITIES if q in part):
            rows.append({"window_origin": origin, "cell": cell, **part[levels].iloc[0].to_dict(), "quantity": quantity,
                         **_summary(part[quantity].to_numpy(float))})
    return pd.DataFrame(rows, columns=[*CELL_COLUMNS[:2], *levels, *CELL_COLUMNS[2:]])


def cell_differences(cells: pd.DataFrame, factors: Sequence[str], references: Mapping[str, float],
                     floor: Mapping[str, float]) -> pd.DataFrame:
    """Rows of CELL_DIFFERENCE_COLUMNS: for each factor of `references` (label -> reference
    level: the base config's value, or the factor's smallest level where that is not one of its
    levels), every cell against the cell with that factor at its reference level and every other
    factor (of `factors`) alike, where the study has that cell. z = |mean - mean_reference| /
    sqrt(se^2 + se_reference^2) needs replicates in both; z_chaos is the difference against the
    chaos floor (as level_statistics). The cell's level_<label> columns follow."""
    levels = [f"{LEVEL_PREFIX}{f}" for f in factors]
    rows = []
    for factor, reference in references.items():
        column = f"{LEVEL_PREFIX}{factor}"
        others = [f"{LEVEL_PREFIX}{f}" for f in factors if f != factor]
        first = reference if (cells[column] == reference).any() else cells[column].min()
        matched = cells[cells[column] == first].set_index([*others, "window_origin", "quantity"])
        for row in cells[cells[column] != first].itertuples(index=False):
            row = row._asdict()
            at = (*(row[c] for c in others), row["window_origin"], row["quantity"])
            if at not in matched.index:
                continue
            ref = matched.loc[at]
            combined_se = math.hypot(row["se"], ref["se"])
            difference = row["mean"] - ref["mean"]
            z = abs(difference) / combined_se if combined_se > 0 else math.nan
            ratio = row["sd"] / ref["sd"] if ref["sd"] > 0 else math.nan
            chaos = floor.get(row["quantity"])
            rows.append({
                "window_origin": row["window_origin"], "factor": factor, "level": as_level(row[column]),
                "reference_level": as_level(first), "cell": row["cell"], "reference_cell": ref["cell"],
                "quantity": row["quantity"], "n": row["n"], "n_reference": int(ref["n"]), "mean": row["mean"],
                "mean_reference": float(ref["mean"]), "difference": difference, "z": z, "sd_ratio": ratio,
                "means_agree": bool(z <= Z_LIMIT) if z == z else None,
                "spreads_alike": bool(1 / SPREAD_RATIO_LIMIT <= ratio <= SPREAD_RATIO_LIMIT) if ratio == ratio else None,
                "z_chaos": difference / (chaos * math.sqrt(1 / row["n"] + 1 / ref["n"])) if chaos else math.nan,
                **{c: row[c] for c in levels}})
    return pd.DataFrame(rows, columns=[*CELL_DIFFERENCE_COLUMNS, *levels])


def pooled_spread(cells: pd.DataFrame) -> pd.DataFrame:
    """Rows of POOLED_COLUMNS: per origin and quantity, the sd pooled over the cells with
    replicates, sqrt(sum (n_i - 1) sd_i^2 / sum (n_i - 1)); empty without replicates."""
    rows = []
    replicated = cells[cells["n"] > 1]
    for (origin, quantity), part in replicated.groupby(["window_origin", "quantity"], sort=False):
        df = int((part["n"] - 1).sum())
        rows.append({"window_origin": origin, "quantity": quantity, "cells": len(part), "drops": int(part["n"].sum()),
                     "df": df, "pooled_sd": math.sqrt(float(((part["n"] - 1) * part["sd"] ** 2).sum()) / df)})
    return pd.DataFrame(rows, columns=POOLED_COLUMNS)


def _fit_and_score(train: pd.DataFrame, test: pd.DataFrame, models_config: Mapping) -> list[dict]:
    """Both models tuned on `train` and scored on `test`; no rows where the drops are too few
    for two CV folds or for a test R^2 (fewer than two test drops)."""
    grids = hyperparameter_grids(models_config)
    folds = min(int(models_config["cv_folds"]), len(train) // MIN_TRAIN_PER_FOLD)
    if folds < 2 or len(test) < 2:
        return []
    settings = dict(models_config, cv_folds=folds)
    rows = []
    for model in MODEL_KEYS:
        tuned = tune(model, train[FEATURE_COLUMNS], train[LABEL_COLUMN].to_numpy(), grids[model], settings)
        predicted = tuned.pipeline.predict(test[FEATURE_COLUMNS])
        rows.append({"model": model, "n_train": len(train), "n_test": len(test), "cv_r2_mean": tuned.cv_r2_mean,
                     **error_scores(test[LABEL_COLUMN].to_numpy(), predicted)})
    return rows


def model_scores(table: pd.DataFrame, factors: Sequence[str], models_config: Mapping, origin: str) -> pd.DataFrame:
    """Rows of SCORE_COLUMNS: the paper's protocol, then level-wise splits of each of `factors`
    (the caller leaves out the density, whose levels the models must never be split by)."""
    rows = []
    if len(table) < 2:
        return pd.DataFrame(rows, columns=SCORE_COLUMNS)
    train_ids, test_ids = split_drop_ids(table["drop_id"], float(models_config["test_fraction"]),
                                         int(models_config["split_seed"]))
    indexed = table.set_index("drop_id")
    for row in _fit_and_score(indexed.loc[train_ids], indexed.loc[test_ids], models_config):
        rows.append({"window_origin": origin, "protocol": "paper_split", "factor": "", "level": math.nan, **row})
    for factor in factors:
        column = f"{LEVEL_PREFIX}{factor}"
        levels = sorted(table[column].unique())
        if len(levels) < 2:
            continue
        for level in levels:
            held = table[column] == level
            for protocol, train, test in (("leave_level_out", table[~held], table[held]),
                                          ("train_on_level", table[held], table[~held])):
                for row in _fit_and_score(train, test, models_config):
                    rows.append({"window_origin": origin, "protocol": protocol, "factor": factor,
                                 "level": as_level(level), **row})
    return pd.DataFrame(rows, columns=SCORE_COLUMNS)


def paired_differences(drops: pd.DataFrame, features: pd.DataFrame, window_s: float, origin: str,
                       floor: Mapping[str, float], resamples: int, seed: int, confidence: float) -> pd.DataFrame:
    """Rows of TWIN_COLUMNS, one per quantity: drop minus twin over the pairs whose drops are
    both included; empty for a study without twins."""
    if "twin_key" not in drops or not drops["twin_key"].fillna("").astype(str).str.len().any():
        return pd.DataFrame(columns=TWIN_COLUMNS)
    rows = features[features["window_origin"] == origin]
    table = window_table(drops, rows, window_s).merge(drops[["drop_id", "study_key", "twin_key"]], on="drop_id")
    by_key = table.set_index("study_key")
    pairs = table[table["twin_key"].fillna("").astype(str).isin(by_key.index)]
    if pairs.empty:  # every pair lost a drop (excluded, capped)
        return pd.DataFrame(columns=TWIN_COLUMNS)
    rng = np.random.default_rng(seed)
    picks = rng.integers(0, len(pairs), (resamples, len(pairs)))
    tail = 100 * (1 - confidence) / 2
    out = []
    for quantity in QUANTITIES:
        difference = pairs[quantity].to_numpy(float) - by_key.loc[pairs["twin_key"], quantity].to_numpy(float)
        n = len(difference)
        sd = float(np.std(difference, ddof=1)) if n > 1 else math.nan
        means = difference[picks].mean(axis=1)
        chaos = math.sqrt(2) * floor[quantity] if quantity in floor else math.nan
        out.append({"window_origin": origin, "quantity": quantity, "n": n, "mean": float(difference.mean()),
                    "se": sd / math.sqrt(n) if n > 1 else math.nan, "low": float(np.percentile(means, tail)),
                    "high": float(np.percentile(means, 100 - tail)), "sd": sd, "chaos_sd": chaos,
                    "z_chaos": float(difference.mean()) / (chaos / math.sqrt(n)) if chaos == chaos else math.nan})
    return pd.DataFrame(out, columns=TWIN_COLUMNS)


# bed_comparison's campaigns, as a study's twin comparison names them: the twins are the
# "shared" campaign, the study's own drops the "independent" one ("surface": their y measured
# from their own bed's surface).
TWIN_CAMPAIGNS = {"shared": "twin", "independent": "drop", "surface": "drop_surface",
                  "independent-shared": "drop-twin", "surface-shared": "drop_surface-twin"}


def _pair_frames(drops: pd.DataFrame, features: pd.DataFrame, origin: str):
    """The study's drops with twins and those twins as two campaigns of bed_comparison, each
    pair sharing one drop_id (the position of the study's drop among them) and one density_key
    (the pair's), so that one twin of several drops appears once per pair."""
    rows = features[features["window_origin"] == origin].drop(columns="window_origin")
    keyed = drops.set_index("study_key")
    own = drops[~drops["twin_only"].astype(bool) & drops["twin_key"].fillna("").astype(str).isin(keyed.index)]
    frames = []
    for chosen in (own, keyed.loc[own["twin_key"]].reset_index()):
        frame = chosen.assign(pair=range(len(own)))
        frame_features = rows.merge(frame[["drop_id", "pair"]], on="drop_id").drop(columns="drop_id")
        frame = frame.assign(drop_id=frame["pair"], density_key=[f"pair_{k}" for k in frame["pair"]])
        frame_features = frame_features.rename(columns={"pair": "drop_id"}).assign(
            density_key=lambda t: [f"pair_{k}" for k in t["drop_id"]])
        frames.append((frame.drop(columns="pair"), frame_features))
    return frames


def twin_scores(drops: pd.DataFrame, features: pd.DataFrame, window_s: float, origin: str,
                hyperparameters: Mapping[str, dict], uncertainty: Mapping, random_state: int) -> dict:
    """Tables scores, bootstrap, ranking (bed_comparison's columns, campaigns renamed by
    TWIN_CAMPAIGNS) of one window origin; empty tables for a study without twins or with fewer
    pairs than K-fold splits."""
    empty = {"scores": pd.DataFrame(columns=bed_comparison.SCORE_COLUMNS),
             "bootstrap": pd.DataFrame(columns=bed_comparison.BOOTSTRAP_COLUMNS),
             "ranking": pd.DataFrame(columns=bed_comparison.RANKING_COLUMNS)}
    if "twin_key" not in drops or not drops["twin_key"].fillna("").astype(str).str.len().any():
        return empty
    (own, own_features), (twin, twin_features) = _pair_frames(drops, features, origin)
    paired = bed_comparison.paired_drops(twin, own)
    if len(paired) < int(uncertainty["kfold_splits"]):
        return empty
    tables = bed_comparison.campaign_tables(twin, twin_features, own, own_features, paired, window_s)
    _, out_of_fold = bed_comparison.kfold_scores(tables, hyperparameters, int(uncertainty["kfold_repeats"]),
                                                 int(uncertainty["kfold_splits"]), int(uncertainty["seed"]),
                                                 random_state)
    result = {
        "scores": bed_comparison.score_summary(out_of_fold, float(uncertainty["confidence"])),
        "bootstrap": bed_comparison.bootstrap_difference(out_of_fold, int(uncertainty["bootstrap_resamples"]),
                                                         int(uncertainty["seed"]), float(uncertainty["confidence"])),
        "ranking": bed_comparison.feature_ranking(tables, hyperparameters, random_state),
    }
    return {name: table.assign(campaign=table["campaign"].map(TWIN_CAMPAIGNS), window_origin=origin)
            for name, table in result.items()}
