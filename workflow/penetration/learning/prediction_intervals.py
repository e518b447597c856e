"""Prediction intervals for every drop, their coverage on four sets of drops, and the models
beside the paper's two.

A point prediction of d_pen says nothing of how sure the model is. For every model (the
paper's Ridge and Random Forest, and gradient boosting, a Gaussian process and k-nearest
neighbours in the same scaler + regressor Pipeline) three kinds of interval at each confidence
level of ``prediction_intervals.confidence_levels``:

* ``split_conformal`` (MAPIE SplitConformalRegressor): the model fitted on a share
  ``1 - calibration_fraction`` of the training drops; the absolute residuals of the others set
  the half-width. Valid whatever the model, but 20 calibration drops give a coarse quantile.
* ``cv_plus`` (MAPIE CrossConformalRegressor, method "plus": jackknife+ over K folds): every
  training drop's out-of-fold residual calibrates, around the predictions of the K fold
  models; the point is the model fitted on all training drops, the paper's prediction.
* ``native``, where the model has one: the Random Forest as a quantile regression forest
  (Meinshausen 2006: the training labels weighted by how often they share a leaf with the
  drop, their weighted quantiles the interval; the point stays the forest's mean), and the
  Gaussian process's posterior mean +- z sd (the sd includes the fitted white noise).

Conformal coverage is a promise for drops exchangeable with the calibration drops. It is
measured on the paper's test drops, out of fold over all drops (the repeated K-fold of the
score study, same folds), on drops that fell on beds of their own (trained on the shared
bed), and in extrapolation (trained below ``beyond.extrapolation.train_below_kg_m3``, tested
on the campaign drops above it and on the extra drops beyond the campaign's range), where it
should fail. Each prediction carries a flag, ``outside_training_range``: some feature of the
drop lies outside the range its training drops span.

Every interval is set beside the noise floor: a model cannot honestly be surer than the chaos
of the drop itself. The replicate drops give sigma(rho), the scatter of d_pen at a density
(learning/noise_floor.py); the narrowest interval that can cover the chaos alone at
confidence c is 2 z_c sigma(rho) (z_c the normal quantile at (1 + c) / 2).

The paper's two models keep the hyperparameters of metrics.json (their refitted test
predictions are checked to equal predictions.csv: the campaign's numbers are not touched);
the further models are tuned here with models.tune on the same training drops and CV folds.
The resampling sets reuse each model's hyperparameters, as the score study does. SI units.
"""
from __future__ import annotations

import gzip
import json
import logging
import math
from dataclasses import dataclass
from statistics import NormalDist
from typing import Mapping, Sequence

import numpy as np
import pandas as pd
from mapie.regression import CrossConformalRegressor, SplitConformalRegressor
from sklearn.base import clone
from sklearn.model_selection import KFold
from sklearn.pipeline import Pipeline

from penetration.learning import evaluation, interval_sizes, models
from penetration.learning import noise_floor as chaos
from penetration.runtime import atomic_path
from penetration.vocabulary import (ALL_MODEL_KEYS, DENSITY_COLUMN, FEATURE_COLUMNS, FURTHER_MODEL_KEYS,
                                    INTERVAL_COLUMNS, INTERVAL_METHOD_KEYS, INTERVAL_SET_KEYS, LABEL_COLUMN,
                                    MODEL_KEYS, NATIVE_INTERVAL_MODELS)

LOG = logging.getLogger("penetration.learning.prediction_intervals")
COLUMNS = [column.name for column in INTERVAL_COLUMNS]
COVERAGE_COLUMNS = ["set", "model", "method", "confidence", "n_drops", "n_predictions", "coverage",
                    "coverage_low", "coverage_high", "mean_width_m", "median_width_m",
                    "median_width_over_noise_floor", "outside_training_range_fraction",
                    "coverage_inside_range", "coverage_outside_range"]
MODEL_TABLE_COLUMNS = ["model", "hyperparameters", "cv_r2_mean", "cv_r2_std", "test_r2", "test_r2_low",
                       "test_r2_high", "test_mae_m", "test_mae_low_m", "test_mae_high_m", "test_rmse_m",
                       "test_rmse_low_m", "test_rmse_high_m", "test_r2_minus_forest", "test_r2_minus_forest_low",
                       "test_r2_minus_forest_high"]
# Every model's test R^2 is also compared with the paper's forest, on the same resamples.
REFERENCE_MODEL = "random_forest"
# Confidence of the binomial interval on a measured coverage.
COVERAGE_INTERVAL_CONFIDENCE = 0.95


# ----------------------------------------------------------------------------- settings

@dataclass(frozen=True)
class IntervalSettings:
    confidence_levels: tuple[float, ...]
    calibration_fraction: float
    cv_plus_folds: int
    seed: int
    kfold_repeats: int
    kfold_splits: int
    kfold_seed: int
    train_below_kg_m3: float
    bootstrap_resamples: int
    bootstrap_confidence: float

    def calibration_drops(self, n_train: int) -> int:
        return interval_sizes.calibration_drops(self.calibration_fraction, n_train)

    def shortfall(self, n_train: int) -> str | None:
        """Why n_train training drops are too few for these interval makers (None if enough)."""
        return interval_sizes.shortfall(self.confidence_levels, self.calibration_fraction, self.cv_plus_folds, n_train)

    @classmethod
    def from_config(cls, config: Mapping) -> "IntervalSettings":
        own, uncertainty = config["prediction_intervals"], config["beyond"]["uncertainty"]
        return cls(tuple(float(c) for c in own["confidence_levels"]), float(own["calibration_fraction"]),
                   int(own["cv_plus_folds"]), int(own["seed"]), int(uncertainty["kfold_repeats"]),
                   int(uncertainty["kfold_splits"]), int(uncertainty["seed"]),
                   float(config["beyond"]["extrapolation"]["train_below_kg_m3"]),
                   int(uncertainty["bootstrap_resamples"]), float(uncertainty["confidence"]))


# ------------------------------------------------------------------ the interval makers

def normal_quantile(confidence: float) -> float:
    """z with P(|Z| <= z) = confidence for a standard normal Z."""
    return NormalDist().inv_cdf(0.5 + confidence / 2.0)


def weighted_quantiles(values: np.ndarray, weights: np.ndarray, quantiles: Sequence[float]) -> np.ndarray:
    """Quantiles of each row's weighted empirical distribution: weights (targets, n) over the
    n values; the smallest value whose cumulative weight reaches q (an inverse CDF, no
    interpolation). Returns (targets, len(quantiles))."""
    order = np.argsort(values, kind="stable")
    sorted_values = values[order]
    cumulative = np.cumsum(weights[:, order], axis=1)
    cumulative /= cumulative[:, -1:]
    out = np.empty((weights.shape[0], len(quantiles)))
    for j, q in enumerate(quantiles):
        # A tolerance: cumulative sums of weights like 1/3 miss q = 1 by an ulp.
        index = (cumulative < q - 1e-12).sum(axis=1)
        out[:, j] = sorted_values[np.minimum(index, len(values) - 1)]
    return out


def quantile_forest_weights(pipeline: Pipeline, X_train: pd.DataFrame, X_targets: pd.DataFrame) -> np.ndarray:
    """Meinshausen's weights of a fitted forest pipeline: w_i(x) = mean over trees of
    1[x and training drop i share a leaf] / (training drops in that leaf). Every training
    drop counts in its leaf, not only the tree's bootstrap sample. Rows sum to 1."""
    forest = pipeline[-1]
    train_leaves = forest.apply(pipeline[:-1].transform(X_train))      # (n_train, trees)
    target_leaves = forest.apply(pipeline[:-1].transform(X_targets))   # (targets, trees)
    weights = np.zeros((len(target_leaves), len(train_leaves)))
    for tree in range(train_leaves.shape[1]):
        same = target_leaves[:, tree][:, None] == train_leaves[:, tree][None, :]
        weights += same / same.sum(axis=1, keepdims=True)
    return weights / train_leaves.shape[1]


@dataclass
class Interval:
    """Point predictions (targets,) and the interval's ends (targets, levels), in metres."""

    predicted_m: np.ndarray
    lower_m: np.ndarray
    upper_m: np.ndarray


class IntervalModel:
    """One model's interval makers, fitted on one set of training drops."""

    def __init__(self, name: str, pipeline: Pipeline, settings: IntervalSettings, n_jobs: int = 1):
        self.name, self.pipeline, self.settings, self.n_jobs = name, pipeline, settings, n_jobs

    def fit(self, X_train: pd.DataFrame, y_train_m: np.ndarray) -> "IntervalModel":
        s, n = self.settings, len(X_train)
        levels = list(s.confidence_levels)
        shortfall = s.shortfall(n)
        if shortfall:
            raise ValueError(shortfall)
        n_calibration = s.calibration_drops(n)
        order = np.random.default_rng(s.seed).permutation(n)
        proper, calibration = order[n_calibration:], order[:n_calibration]
        self.split = SplitConformalRegressor(clone(self.pipeline), confidence_level=levels, prefit=False)
        self.split.fit(X_train.iloc[proper], y_train_m[proper])
        self.split.conformalize(X_train.iloc[calibration], y_train_m[calibration])
        self.cv_plus = CrossConformalRegressor(clone(self.pipeline), confidence_level=levels, method="plus",
                                               cv=KFold(s.cv_plus_folds, shuffle=True, random_state=s.seed),
                                               n_jobs=self.n_jobs)
        self.cv_plus.fit_conformalize(X_train, y_train_m)
        self.full = clone(self.pipeline).fit(X_train, y_train_m)
        self.X_train, self.y_train_m = X_train, np.asarray(y_train_m, float)
        return self

    def predict(self, X: pd.DataFrame) -> dict[str, Interval]:
        intervals = {}
        point, bounds = self.split.predict_interval(X, allow_infinite_bounds=True)
        intervals["split_conformal"] = Interval(point, bounds[:, 0, :], bounds[:, 1, :])
        # aggregate None: the point is the model fitted on all training drops.
        point, bounds = self.cv_plus.predict_interval(X, aggregate_point_predictions=None,
                                                      allow_infinite_bounds=True)
        intervals["cv_plus"] = Interval(point, bounds[:, 0, :], bounds[:, 1, :])
        levels = np.asarray(self.settings.confidence_levels)
        if self.name not in NATIVE_INTERVAL_MODELS:
            return intervals
        if self.name == "random_forest":
            weights = quantile_forest_weights(self.full, self.X_train, X)
            tails = [*(0.5 - levels / 2), *(0.5 + levels / 2)]
            q = weighted_quantiles(self.y_train_m, weights, tails)
            intervals["native"] = Interval(self.full.predict(X), q[:, :len(levels)], q[:, len(levels):])
        elif self.name == "gaussian_process":
            mean, sd = self.full[-1].predict(self.full[:-1].transform(X), return_std=True)
            z = np.array([normal_quantile(c) for c in levels])
            intervals["native"] = Interval(mean, mean[:, None] - z * sd[:, None], mean[:, None] + z * sd[:, None])
        return intervals


def outside_range(X_train: pd.DataFrame, X: pd.DataFrame) -> np.ndarray:
    """Whether some feature of each row lies outside the training drops' [min, max]."""
    low, high = X_train.min().to_numpy(float), X_train.max().to_numpy(float)
    values = X.to_numpy(float)
    return ((values < low) | (values > high)).any(axis=1)


def interval_rows(set_key: str, repeat: int, targets: pd.DataFrame, fitted: IntervalModel,
                  flags: np.ndarray) -> pd.DataFrame:
    """Rows of intervals.csv for one fitted model and its target drops (all methods, levels)."""
    frames = []
    real = targets[LABEL_COLUMN].to_numpy(float)
    for method, interval in fitted.predict(targets[FEATURE_COLUMNS]).items():
        for j, confidence in enumerate(fitted.settings.confidence_levels):
            lower, upper = interval.lower_m[:, j], interval.upper_m[:, j]
            frames.append(pd.DataFrame({
                "set": set_key, "repeat": repeat, "drop_id": targets.index.to_numpy(),
                DENSITY_COLUMN: targets[DENSITY_COLUMN].to_numpy(), "model": fitted.name, "method": method,
                "confidence": confidence, "real_m": real, "predicted_m": interval.predicted_m,
                "lower_m": lower, "upper_m": upper, "covered": (lower <= real) & (real <= upper),
                "outside_training_range": flags}))
    return pd.concat(frames, ignore_index=True)


def predict_sets(pipelines: Mapping[str, Pipeline], train: pd.DataFrame, target_sets: Mapping[str, pd.DataFrame],
                 settings: IntervalSettings, repeat: int = 0, n_jobs: int = 1) -> pd.DataFrame:
    """Fit every model's interval makers on ``train`` and predict each named set of targets."""
    X_train, y_train = train[FEATURE_COLUMNS], train[LABEL_COLUMN].to_numpy(float)
    frames = []
    for name, pipeline in pipelines.items():
        fitted = IntervalModel(name, pipeline, settings, n_jobs).fit(X_train, y_train)
        for set_key, targets in target_sets.items():
            if len(targets):
                flags = outside_range(X_train, targets[FEATURE_COLUMNS])
                frames.append(interval_rows(set_key, repeat, targets, fitted, flags))
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=COLUMNS)


# ------------------------------------------------------------------- the further models

@dataclass
class ModelChoice:
    pipeline: Pipeline          # unfitted, with the chosen hyperparameters
    hyperparameters: dict       # JSON-ready
    cv_r2_mean: float
    cv_r2_std: float


def choose_models(train: pd.DataFrame, metrics: Mapping, models_config: Mapping) -> dict[str, ModelChoice]:
    """The paper's two as metrics.json has them; each further model tuned by models.tune on
    the same training drops and CV folds."""
    random_state = int(models_config["random_state"])
    chosen = {}
    for name in MODEL_KEYS:
        scores = metrics["models"][name]
        chosen[name] = ModelChoice(evaluation.fixed_pipeline(name, scores["best_params"], random_state),
                                   dict(scores["best_params"]), float(scores["cv_r2_mean"]),
                                   float(scores["cv_r2_std"]))
    grids = models.hyperparameter_grids(models_config)
    for name in FURTHER_MODEL_KEYS:
        if name not in grids:
            raise ValueError(f"config key 'models.{name}': the grid of a further model is missing")
        tuned = models.tune(name, train[FEATURE_COLUMNS], train[LABEL_COLUMN].to_numpy(float), grids[name],
                            models_config)
        unfitted = clone(tuned.pipeline)
        chosen[name] = ModelChoice(unfitted, models.json_ready(tuned.best_params), tuned.cv_r2_mean,
                                   tuned.cv_r2_std)
    return chosen


def model_table(chosen: Mapping[str, ModelChoice], test: pd.DataFrame, test_predictions: Mapping[str, np.ndarray],
                settings: IntervalSettings) -> pd.DataFrame:
    """The paper's Table 2 for every model: hyperparameters, CV R^2 and the test scores with
    their paired-bootstrap intervals over the test drops, and the difference of each model's
    test R^2 from the paper's forest's on the same resamples."""
    real = test[LABEL_COLUMN].to_numpy(float)
    others = [name for name in chosen if name != REFERENCE_MODEL]
    boot = evaluation.paired_bootstrap(real, test_predictions, settings.bootstrap_resamples, settings.seed,
                                       settings.bootstrap_confidence,
                                       differences=[(name, REFERENCE_MODEL) for name in others])
    boot = boot.set_index(["model", "metric"])
    rows = []
    for name, choice in chosen.items():
        row = {"model": name, "hyperparameters": json.dumps(choice.hyperparameters, sort_keys=True),
               "cv_r2_mean": choice.cv_r2_mean, "cv_r2_std": choice.cv_r2_std}
        for metric, column, suffix in (("r2", "test_r2", ""), ("mae_m", "test_mae", "_m"),
                                       ("rmse_m", "test_rmse", "_m")):
            entry = boot.loc[(name, metric)]
            row[f"{column}{suffix}"] = float(entry["estimate"])
            row[f"{column}_low{suffix}"] = float(entry["low"])
            row[f"{column}_high{suffix}"] = float(entry["high"])
        difference = (boot.loc[(f"{name}-{REFERENCE_MODEL}", "r2")] if name != REFERENCE_MODEL
                      else pd.Series({"estimate": 0.0, "low": 0.0, "high": 0.0}))
        row.update(test_r2_minus_forest=float(difference["estimate"]),
                   test_r2_minus_forest_low=float(difference["low"]),
                   test_r2_minus_forest_high=float(difference["high"]))
        rows.append(row)
    return pd.DataFrame(rows, columns=MODEL_TABLE_COLUMNS)


# --------------------------------------------------------------------------- coverage

def wilson_interval(successes: int, n: int, confidence: float = COVERAGE_INTERVAL_CONFIDENCE
                    ) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (NaN, NaN for n = 0)."""
    if n == 0:
        return math.nan, math.nan
    z, p = normal_quantile(confidence), successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def noise_floor_width_m(densities_kg_m3, confidence: float, statistics: pd.DataFrame | None) -> np.ndarray:
    """2 z_c sigma(rho): the width of the interval that covers the chaos of the drop alone
    (NaN without replicate drops)."""
    densities = np.asarray(densities_kg_m3, float)
    if statistics is None:
        return np.full(densities.shape, math.nan)
    return 2.0 * normal_quantile(confidence) * np.sqrt(chaos.noise_variance_at(densities, statistics))


def coverage_table(intervals: pd.DataFrame, statistics: pd.DataFrame | None) -> pd.DataFrame:
    """Per set, model, method and confidence: coverage with its Wilson interval (n = the
    distinct drops: the K-fold's repeats see the same drops again), the widths, the width over
    the noise floor, the share of drops outside their training range and the coverage of
    those inside and outside it."""
    rows = []
    keys = ["set", "model", "method", "confidence"]
    for (set_key, name, method, confidence), group in intervals.groupby(keys, sort=False):
        width = (group["upper_m"] - group["lower_m"]).to_numpy(float)
        covered = group["covered"].to_numpy(bool)
        flags = group["outside_training_range"].to_numpy(bool)
        n_drops = int(group["drop_id"].nunique())
        coverage = float(covered.mean())
        low, high = wilson_interval(round(coverage * n_drops), n_drops)
        floor = noise_floor_width_m(group[DENSITY_COLUMN], confidence, statistics)
        rows.append({
            "set": set_key, "model": name, "method": method, "confidence": confidence, "n_drops": n_drops,
            "n_predictions": len(group), "coverage": coverage, "coverage_low": low, "coverage_high": high,
            "mean_width_m": float(np.mean(width)), "median_width_m": float(np.median(width)),
            "median_width_over_noise_floor": float(np.median(width / floor)),
            "outside_training_range_fraction": float(flags.mean()),
            "coverage_inside_range": float(covered[~flags].mean()) if (~flags).any() else math.nan,
            "coverage_outside_range": float(covered[flags].mean()) if flags.any() else math.nan,
        })
    table = pd.DataFrame(rows, columns=COVERAGE_COLUMNS)
    # The vocabulary's order of sets, models and methods; the higher level first.
    rank = {"set": INTERVAL_SET_KEYS, "model": ALL_MODEL_KEYS, "method": INTERVAL_METHOD_KEYS}
    order = table.assign(**{f"{key}_rank": table[key].map({k: i for i, k in enumerate(keys)})
                            for key, keys in rank.items()}, confidence_rank=-table["confidence"])
    order = order.sort_values([f"{key}_rank" for key in (*rank, "confidence")], kind="stable")
    return table.loc[order.index].reset_index(drop=True)


# ------------------------------------------------------------------------ the whole study

@dataclass
class IntervalStudy:
    intervals: pd.DataFrame
    coverage: pd.DataFrame
    models: pd.DataFrame
    summary: dict


def run(config: Mapping, campaign: pd.DataFrame, metrics: Mapping, shipped_predictions: pd.DataFrame,
        independent: pd.DataFrame | None, extra: pd.DataFrame, statistics: pd.DataFrame | None,
        n_jobs: int = 1) -> IntervalStudy:
    """The study on the campaign table (models.window_table indexed by drop_id, main window),
    the independent-bed drops (or None), the extra drops and the replicate statistics (or None)."""
    settings = IntervalSettings.from_config(config)
    models_config = config["models"]
    train_ids, test_ids = models.split_drop_ids(campaign.index, float(models_config["test_fraction"]),
                                                int(models_config["split_seed"]))
    train, test = campaign.loc[train_ids], campaign.loc[np.sort(test_ids)]
    chosen = choose_models(train, metrics, models_config)
    pipelines = {name: choice.pipeline for name, choice in chosen.items()}

    frames = [predict_sets(pipelines, train, {"test": test, "independent_beds": independent
                                              if independent is not None else test.iloc[:0]},
                           settings, n_jobs=n_jobs)]
    test_rows = frames[0][(frames[0]["set"] == "test") & (frames[0]["method"] == "cv_plus")
                          & (frames[0]["confidence"] == settings.confidence_levels[0])]
    test_predictions = {name: test_rows.loc[test_rows["model"] == name, "predicted_m"].to_numpy()
                        for name in chosen}
    reproduced = check_paper_predictions(test, test_predictions, shipped_predictions)
    table = model_table(chosen, test, test_predictions, settings)
    LOG.info("test and independent-bed intervals done; the paper's predictions reproduced: %s", reproduced)

    # The resampled sets train on fewer drops than the paper's split: a set whose training drops
    # are too few (a small campaign) is left out, and the summary says why.
    skipped = {}
    splits = evaluation.kfold_splits(campaign.index, settings.kfold_repeats, settings.kfold_splits,
                                     settings.kfold_seed)
    shortfall = next(filter(None, (settings.shortfall(len(fold_train)) for _, _, fold_train, _ in splits)), None)
    if shortfall:
        skipped["kfold"] = shortfall
    for repeat, fold, fold_train, fold_test in splits if not shortfall else []:
        frames.append(predict_sets(pipelines, campaign.loc[fold_train], {"kfold": campaign.loc[fold_test]},
                                   settings, repeat=repeat, n_jobs=n_jobs))
        LOG.info("K-fold repeat %d fold %d done", repeat, fold)

    below = campaign[DENSITY_COLUMN] < settings.train_below_kg_m3
    shortfall = settings.shortfall(int(below.sum()))
    if shortfall:
        skipped["extrapolation_within"] = skipped["extrapolation_beyond"] = shortfall
    else:
        frames.append(predict_sets(pipelines, campaign[below], {"extrapolation_within": campaign[~below],
                                                                "extrapolation_beyond": extra},
                                   settings, n_jobs=n_jobs))
    for set_key, reason in skipped.items():
        LOG.warning("set %s left out: %s", set_key, reason)
    intervals = pd.concat(frames, ignore_index=True)[COLUMNS]
    coverage = coverage_table(intervals, statistics)
    summary = {
        "settings": {**settings.__dict__, "confidence_levels": list(settings.confidence_levels)},
        "n_train": int(len(train)), "n_test": int(len(test)),
        "n_extrapolation_train": int(below.sum()),
        "sets": {key: int(intervals.loc[intervals["set"] == key, "drop_id"].nunique()) for key in INTERVAL_SET_KEYS},
        "noise_floor_available": statistics is not None,
        "paper_predictions_reproduced": reproduced,
        "skipped_sets": skipped,
        "models": list(chosen),
    }
    return IntervalStudy(intervals, coverage, table, summary)


def write_intervals(path, intervals: pd.DataFrame) -> None:
    """intervals.csv.gz: gzip CSV without a time stamp, so that the same intervals give the same bytes."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(gzip.compress(intervals.to_csv(index=False).encode(), mtime=0))


def check_paper_predictions(test: pd.DataFrame, predictions: Mapping[str, np.ndarray],
                            shipped: pd.DataFrame) -> bool:
    """The refitted Ridge and Random Forest predict the test drops exactly as predictions.csv
    does; anything else means this study does not describe the shipped models (ValueError)."""
    for name in MODEL_KEYS:
        rows = shipped[(shipped["model"] == name) & (shipped["split"] == "test")].set_index("drop_id")
        if sorted(rows.index) != sorted(test.index):
            raise ValueError("the test drops of predictions.csv are not those of the models' split")
        expected = rows.loc[test.index, "predicted_m"].to_numpy(float)
        # predictions.csv holds the shortest repr of each float, which reads back exactly.
        if not np.array_equal(expected, predictions[name]):
            worst = float(np.max(np.abs(expected - predictions[name])))
            raise ValueError(f"{name}: the refitted model's test predictions differ from predictions.csv "
                             f"(by up to {worst:.3g} m)")
    return True
