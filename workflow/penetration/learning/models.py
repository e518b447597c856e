"""Model fitting: Ridge and Random Forest predict the maximum penetration depth from the six
kinematic features of the early window, without ever seeing the bed density.

The paper's modelling stage, section by section:

* Sec. 3.3: 80/20 train/test split of the drops with seed 12345 (:func:`split_drop_ids`).
* Sec. 3.4, Table 2: features standardised, hyperparameters chosen by 5-fold cross-validated
  grid search on the training drops, scored by R2 (:func:`tune`); Table 2 reports the best
  hyperparameters, CV R2, and test R2, MAE and RMSE (Ridge alpha=0.01; Random Forest
  n_estimators=300, max_depth=5, min_samples_leaf=2).
* Sec. 4.1, Fig. 6: normalised residual (predicted - real) / real and the share of test drops
  within +-10 % of it (:func:`normalised_residual`, :func:`fraction_within_band`).
* Sec. 4.1 "Which feature should be used?": feature subsets retrained with the same split and
  hyperparameters (mode ``fixed_hyperparameters``); mode ``retuned`` adds a new grid search.
* Independent beds (penetration/simulation/beds.py): when several drops share one of several beds, the
  test split and the CV folds keep each bed's drops together (:func:`split_drop_ids`,
  :func:`cv_splitter`), so no model is scored on a bed it has seen. One bed for all drops (the
  paper) or one bed per drop leaves nothing to keep together: the drop-wise split above.
* Supplementary b), Fig. 8: test R2 of both models against the window T_MAX, each window
  fitted by the same code (:func:`fit_window`, then :func:`collect_sweep`).

The models beside the paper's two (vocabulary.FURTHER_MODELS: gradient boosting, a Gaussian
process, k-nearest neighbours) get their pipelines and grids here too (:func:`make_pipeline`,
:func:`hyperparameter_grids`); learning/prediction_intervals.py tunes them with :func:`tune`.

SI units: the label, every prediction and error in metres, windows in seconds.

Deliberate differences from the paper, each with its reason:

* Scaling lives inside the model: ``StandardScaler`` and the regressor form one sklearn
  ``Pipeline``, so in cross-validation the scaler is fitted on the training folds only and no
  fold ever sees its validation drops. The paper standardised the training set before CV,
  which leaks the validation folds' mean and variance into the scaler (no effect on trees,
  slightly optimistic CV for Ridge). Test drops never reach any scaler fit in either case.
* The Random Forest grid is searched with one ``GridSearchCV`` over (max_depth,
  min_samples_leaf) at the largest ``n_estimators``; the smaller tree counts are scored on the
  first trees of the same forests (:class:`_ForestPrefixR2`). With a fixed ``random_state``
  the first k trees of a forest are exactly the forest sklearn grows with ``n_estimators=k``
  (each tree's seed is drawn in sequence from ``random_state``), so every candidate's CV score
  equals the plain full-grid search (checked in tests/test_models.py) for 3/4 of the trees.
* Permutation importances are computed by :func:`permutation_importances` (one predict call
  for all shuffles) rather than sklearn.inspection's one call per shuffle: same definition,
  another random stream, tens of times faster for a 300-tree forest.

Cost: a tree on ~64 drops takes ~0.5 ms, nearly all of it sklearn's per-tree Python overhead,
so the forest search is cheapest with one core per forest and GridSearchCV's worker processes
spread over ``n_jobs`` (candidates x folds). Ridge searches run in-process (a fit is ~1 ms).

Public entry points: :func:`fit_window` (one window, plain data out), the writers
:func:`write_window_fit` / :func:`write_sweep`, and :func:`collect_sweep`.
"""
from __future__ import annotations

import json
import logging
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Mapping, Sequence

import numpy as np
import pandas as pd
from sklearn.base import BaseEstimator, RegressorMixin, clone
from sklearn.exceptions import ConvergenceWarning
from sklearn.ensemble import HistGradientBoostingRegressor, RandomForestRegressor
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel
from sklearn.linear_model import Ridge
from sklearn.metrics import mean_absolute_error, r2_score, root_mean_squared_error
from sklearn.model_selection import (GridSearchCV, GroupKFold, GroupShuffleSplit, KFold, ParameterGrid,
                                     train_test_split)
from sklearn.neighbors import KNeighborsRegressor
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import StandardScaler

from penetration.vocabulary import (ALL_MODEL_KEYS, FEATURE_COLUMNS, FURTHER_MODEL_KEYS, LABEL_COLUMN, MODEL_KEYS,
                                    RELATIVE_ERROR_BAND, as_bool)
from penetration.runtime import atomic_path, read_json, write_json

LOG = logging.getLogger("penetration.learning.models")

SUBSET_MODES = ("fixed_hyperparameters", "retuned")
PERMUTATION_REPEATS = 20
# Two windows closer than this (s) are the same window; features.csv stores floats.
WINDOW_TOLERANCE_S = 1e-9

PREDICTION_COLUMNS = [
    "drop_id", "density_kg_m3", "split", "model", "real_m", "predicted_m", "normalised_residual",
]
IMPORTANCE_COLUMNS = ["model", "feature", "kind", "value", "std"]
SUBSET_COLUMNS = [
    "subset", "features", "model", "mode", "cv_r2_mean", "test_r2", "test_mae_m", "test_rmse_m",
    "cv_r2_std", "hyperparameters",
]
SWEEP_COLUMNS = [
    "window_s", "model", "cv_r2_mean", "cv_r2_std", "test_r2", "test_mae_m", "test_rmse_m",
]


# ----------------------------------------------------------------------------------------------
# Inputs
# ----------------------------------------------------------------------------------------------

def window_table(
    drops: pd.DataFrame,
    features: pd.DataFrame,
    window_s: float,
    feature_columns: Sequence[str] = FEATURE_COLUMNS,
) -> pd.DataFrame:
    """Included drops joined with their features for one window, sorted by drop_id.

    Columns: drop_id, density_kg_m3 (carried along for reporting only, never a model input),
    bed_id when the dataset has it (for bed-wise splits, never a model input), the label ``penetration_depth_m`` and ``feature_columns``. Drops with ``included`` false are
    dropped here, before anything is split or fitted.
    """
    carried = ["drop_id", "density_kg_m3", *(["bed_id"] if "bed_id" in drops else []), LABEL_COLUMN]
    included = drops.loc[as_bool(drops["included"]), carried]
    in_window = np.isclose(features["window_s"].to_numpy(float), window_s,
                           rtol=0.0, atol=WINDOW_TOLERANCE_S)
    window_features = features.loc[in_window, ["drop_id", *feature_columns]]
    if window_features["drop_id"].duplicated().any():
        duplicated = sorted(window_features.loc[window_features["drop_id"].duplicated(), "drop_id"])
        raise ValueError(f"window {window_s} s: several feature rows for drops {duplicated}")
    table = included.merge(window_features, on="drop_id", how="left", validate="one_to_one")
    # A left join leaves NaN where an included drop has no row for this window.
    finite = np.isfinite(table[list(feature_columns)].to_numpy(dtype=float)).all(axis=1)
    missing = table.loc[~finite, "drop_id"].tolist()
    if missing:
        raise ValueError(f"window {window_s} s: included drops without (finite) features: {missing}")
    # d_pen may be <= 0: a light intruder whose centre stays above y_sup (surface = highest
    # grain top) is a valid drop; only its normalised residual is undefined.
    if not np.isfinite(table[LABEL_COLUMN]).all():
        raise ValueError("penetration_depth_m must be finite for included drops")
    if len(table) < 2:
        raise ValueError(f"window {window_s} s: only {len(table)} included drops")
    return table.sort_values("drop_id", ignore_index=True)


# ----------------------------------------------------------------------------------------------
# Split, pipelines, grid search
# ----------------------------------------------------------------------------------------------

def beds_shared_by_several(groups: Sequence[int] | None) -> bool:
    """Whether a split must keep beds together: several beds, and some bed under several drops."""
    if groups is None:
        return False
    n_beds = len(np.unique(np.asarray(groups)))
    return 1 < n_beds < len(groups)


def split_drop_ids(drop_ids: Iterable[int], test_fraction: float, split_seed: int,
                   bed_of_drop: Mapping[int, int] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Train and test drop ids: the seed-12345 split of the paper (with the default config).

    ``train_test_split(sorted ids, test_size=test_fraction, random_state=split_seed)``. Sorting
    first makes the split depend on the set of included drops only, not on the row order of
    the input files. The returned arrays keep train_test_split's (shuffled) order, which is the
    row order of the training matrix and therefore fixes the CV folds.

    bed_of_drop (drop id -> bed id): where several drops share one of several beds, whole beds
    go to the test side instead (``GroupShuffleSplit``, test_fraction of the beds, same seed).
    """
    ids = np.sort(np.asarray(list(drop_ids), dtype=int))
    if len(np.unique(ids)) != len(ids):
        raise ValueError("drop ids are not unique")
    groups = None if bed_of_drop is None else np.array([bed_of_drop[i] for i in ids])
    if beds_shared_by_several(groups):
        splitter = GroupShuffleSplit(n_splits=1, test_size=test_fraction, random_state=split_seed)
        train_rows, test_rows = next(splitter.split(ids, groups=groups))
        return ids[train_rows], ids[test_rows]
    train_ids, test_ids = train_test_split(ids, test_size=test_fraction, random_state=split_seed)
    return np.asarray(train_ids), np.asarray(test_ids)


def cv_splitter(models_config: Mapping, groups: Sequence[int] | None):
    """CV folds of the grid search: KFold over drops, or GroupKFold over beds shared by several."""
    folds, seed = int(models_config["cv_folds"]), int(models_config["random_state"])
    if beds_shared_by_several(groups):
        n_beds = len(np.unique(np.asarray(groups)))
        if n_beds < folds:
            raise ValueError(f"{n_beds} training beds cannot fill models.cv_folds = {folds} bed-wise folds")
        return GroupKFold(folds, shuffle=True, random_state=seed)
    return KFold(folds, shuffle=True, random_state=seed)


def make_pipeline(model_name: str, random_state: int) -> Pipeline:
    """StandardScaler followed by the regressor, so scaling is always fitted on training rows."""
    if model_name not in REGRESSORS:
        raise ValueError(f"unknown model {model_name!r}; expected one of {ALL_MODEL_KEYS}")
    return Pipeline([("scaler", StandardScaler()), ("model", REGRESSORS[model_name](random_state))])


GAUSSIAN_PROCESS_LENGTH_SCALES = ("shared", "per_feature")


def gaussian_process_kernel(length_scales: str, n_features: int):
    """amplitude * RBF + white noise, on standardised features: one length scale for all
    features ("shared") or one each ("per_feature", automatic relevance determination). The
    hyperparameters are fitted by maximum marginal likelihood within the bounds."""
    if length_scales not in GAUSSIAN_PROCESS_LENGTH_SCALES:
        raise ValueError(f"unknown Gaussian-process length scales {length_scales!r}; "
                         f"expected one of {GAUSSIAN_PROCESS_LENGTH_SCALES}")
    scale = 1.0 if length_scales == "shared" else np.ones(n_features)
    return (ConstantKernel(1.0, (1e-3, 1e3)) * RBF(scale, (1e-2, 1e3))
            + WhiteKernel(1e-2, (1e-6, 1e1)))


class RBFGaussianProcess(RegressorMixin, BaseEstimator):
    """A Gaussian process on :func:`gaussian_process_kernel`, its length scales named by a string
    so that a grid search can choose them: sklearn's kernels compare equal whenever their
    parameters do elementwise, so a shared length scale of 1 would equal a per-feature one of
    ones as a grid value. normalize_y: the labels are ~10 mm; two optimiser restarts."""

    def __init__(self, length_scales: str = "shared", n_restarts_optimizer: int = 2, random_state: int | None = None):
        self.length_scales = length_scales
        self.n_restarts_optimizer = n_restarts_optimizer
        self.random_state = random_state

    def fit(self, X, y):
        X = np.asarray(X, dtype=float)
        kernel = gaussian_process_kernel(self.length_scales, X.shape[1])
        self.regressor_ = GaussianProcessRegressor(kernel, normalize_y=True, n_restarts_optimizer=self.n_restarts_optimizer,
                                                   random_state=self.random_state)
        with warnings.catch_warnings():
            # A hyperparameter at its bound is the fit's answer, not its failure: a per-feature
            # length scale at the upper bound switches that feature off, the noise at the lower
            # bound is a label the features nearly determine.
            warnings.filterwarnings("ignore", message="The optimal value found for dimension",
                                    category=ConvergenceWarning)
            self.regressor_.fit(X, y)
        self.n_features_in_ = X.shape[1]
        return self

    def predict(self, X, return_std: bool = False):
        """The posterior mean, and with return_std its sd (the fitted white noise included)."""
        return self.regressor_.predict(np.asarray(X, dtype=float), return_std=return_std)


# The regressor of every model of the vocabulary, from the random state. A model added there
# gets its regressor here and its grid under the config's models.<key> (and the schema).
REGRESSORS = {
    "ridge": lambda random_state: Ridge(),
    # One core per forest: trees of ~80 drops take well under a millisecond each, so per-tree
    # Python overhead dominates and threads would only contend for the GIL; the cores go to
    # GridSearchCV's candidate x fold processes instead.
    "random_forest": lambda random_state: RandomForestRegressor(random_state=random_state, n_jobs=1),
    # No early stopping: with ~64 drops per fold a validation split would starve the fit.
    "hist_gradient_boosting": lambda random_state: HistGradientBoostingRegressor(random_state=random_state,
                                                                                 early_stopping=False),
    "gaussian_process": lambda random_state: RBFGaussianProcess(random_state=random_state),
    "k_nearest_neighbours": lambda random_state: KNeighborsRegressor(),
}


def _none_or_int(value):
    return None if value is None else int(value)


def hyperparameter_grids(models_config: Mapping) -> dict[str, dict[str, list]]:
    """The grids of the config's ``models`` section, keyed by model name (YAML null -> None):
    the paper's two always, each further model whose grid the section has."""
    forest = models_config["random_forest"]
    grids = {
        "ridge": {"alpha": [float(a) for a in models_config["ridge_alpha"]]},
        "random_forest": {
            "n_estimators": [int(n) for n in forest["n_estimators"]],
            "max_depth": [_none_or_int(d) for d in forest["max_depth"]],
            "min_samples_leaf": [int(m) for m in forest["min_samples_leaf"]],
        },
    }
    # The further models' grids as the config gives them (the schema checks their types).
    for key in FURTHER_MODEL_KEYS:
        if key in models_config:
            grids[key] = {name: list(values) for name, values in models_config[key].items()}
    return grids


def _tree_count_key(n_trees: int) -> str:
    return f"r2_{n_trees}_trees"


class _ForestPrefixR2:
    """Multi-metric scorer: R2 of the forests made of the first k trees, for each k.

    Reproduces ``RandomForestRegressor.predict`` for ``n_estimators=k`` exactly: the tree
    predictions are summed in tree order in float64 and divided by k.
    """

    def __init__(self, tree_counts: Sequence[int]):
        self.tree_counts = sorted(int(n) for n in tree_counts)

    def __call__(self, pipeline: Pipeline, X, y) -> dict[str, float]:
        forest = pipeline[-1]
        if len(forest.estimators_) < self.tree_counts[-1]:
            raise ValueError("forest has fewer trees than the largest tree count scored")
        # The forest converts inputs to float32 before asking its trees; do the same.
        X_scaled = np.ascontiguousarray(pipeline[:-1].transform(X), dtype=np.float32)
        per_tree = np.stack([tree.predict(X_scaled, check_input=False)
                             for tree in forest.estimators_[: self.tree_counts[-1]]])
        running_sum = np.cumsum(per_tree, axis=0)
        return {_tree_count_key(n): r2_score(y, running_sum[n - 1] / n) for n in self.tree_counts}


@dataclass
class Tuned:
    """Result of one grid search on the training drops."""

    model_name: str
    best_params: dict           # without the "model__" prefix
    cv_r2_mean: float           # mean over the CV folds of the best candidate
    cv_r2_std: float            # population std (ddof=0) over those folds, as GridSearchCV
    candidates: pd.DataFrame    # one row per candidate, in ParameterGrid order
    pipeline: Pipeline          # best candidate refitted on all training drops


def tune(
    model_name: str,
    X_train: pd.DataFrame,
    y_train_m: np.ndarray,
    grid: Mapping[str, Sequence],
    models_config: Mapping,
    groups: Sequence[int] | None = None,
) -> Tuned:
    """K-fold grid search (scoring R2) on the training drops, then refit of the best candidate.

    Folds: ``KFold(cv_folds, shuffle=True, random_state)``, bed-wise (:func:`cv_splitter`)
    when ``groups`` (bed id per training row) has beds shared by several drops; candidates are ranked by mean CV R2
    and ties go to the first candidate in ``ParameterGrid`` order, as in GridSearchCV. A grid
    with one value per parameter gives the CV score of fixed hyperparameters.
    """
    random_state = int(models_config["random_state"])
    # A Ridge fit takes ~1 ms: worker processes would cost more than they save.
    n_jobs = int(models_config.get("n_jobs", 1)) if model_name == "random_forest" else 1
    cv = cv_splitter(models_config, groups)
    pipeline = make_pipeline(model_name, random_state)
    grid = {name: list(values) for name, values in grid.items()}

    if model_name == "random_forest" and "n_estimators" in grid:
        tree_counts = sorted(set(int(n) for n in grid["n_estimators"]))
        searched = {name: values for name, values in grid.items() if name != "n_estimators"}
        pipeline.set_params(model__n_estimators=tree_counts[-1])
        scoring = _ForestPrefixR2(tree_counts)
        score_keys = {n: _tree_count_key(n) for n in tree_counts}
    else:
        searched, scoring, score_keys = grid, {"r2": "r2"}, None

    search = GridSearchCV(
        pipeline,
        {f"model__{name}": values for name, values in searched.items()},
        scoring=scoring,
        refit=False,
        cv=cv,
        n_jobs=n_jobs,
        error_score="raise",
    )
    search.fit(X_train, y_train_m, groups=np.asarray(groups) if beds_shared_by_several(groups) else None)
    results = search.cv_results_
    n_splits = cv.get_n_splits()

    # One row per candidate of the full grid, in the order GridSearchCV would have used.
    searched_params = [_strip_prefix(params) for params in results["params"]]
    rows = []
    for params in ParameterGrid(grid):
        i = searched_params.index({k: v for k, v in params.items() if k in searched})
        key = score_keys[int(params["n_estimators"])] if score_keys else "r2"
        folds = [float(results[f"split{k}_test_{key}"][i]) for k in range(n_splits)]
        rows.append({"params": dict(params), "cv_r2_mean": float(np.mean(folds)),
                     "cv_r2_std": float(np.std(folds)), "cv_r2_folds": folds})
    candidates = pd.DataFrame(rows)
    means = np.nan_to_num(candidates["cv_r2_mean"].to_numpy(), nan=-np.inf)
    best = candidates.iloc[int(np.argmax(means))]  # argmax: first of equal maxima

    best_pipeline = clone(pipeline).set_params(**{f"model__{k}": v for k, v in best["params"].items()})
    best_pipeline.fit(X_train, y_train_m)
    LOG.info("%s: best %s, CV R2 %.4f +- %.4f over %d candidates", model_name,
             best["params"], best["cv_r2_mean"], best["cv_r2_std"], len(candidates))
    return Tuned(model_name, dict(best["params"]), float(best["cv_r2_mean"]),
                 float(best["cv_r2_std"]), candidates, best_pipeline)


def _strip_prefix(params: Mapping) -> dict:
    return {name.removeprefix("model__"): value for name, value in params.items()}


# ----------------------------------------------------------------------------------------------
# Scores and importances
# ----------------------------------------------------------------------------------------------

def normalised_residual(predicted_m: np.ndarray, real_m: np.ndarray) -> np.ndarray:
    """(predicted - real) / real, the paper's normalised residual (dimensionless).

    NaN where real <= 0 (no relative error of a zero or negative depth); such drops count as
    outside the band in fraction_within_band.
    """
    real_m = np.asarray(real_m, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(real_m > 0, (np.asarray(predicted_m, dtype=float) - real_m) / real_m, np.nan)


def fraction_within_band(residuals: np.ndarray, band: float = RELATIVE_ERROR_BAND) -> float:
    """Share of drops whose normalised residual lies in [-band, +band] (paper: +-10 %)."""
    return float(np.mean(np.abs(np.asarray(residuals, dtype=float)) <= band))


def error_scores(real_m: np.ndarray, predicted_m: np.ndarray) -> dict[str, float]:
    """Test R2, MAE (m) and RMSE (m)."""
    return {
        "test_r2": float(r2_score(real_m, predicted_m)),
        "test_mae_m": float(mean_absolute_error(real_m, predicted_m)),
        "test_rmse_m": float(root_mean_squared_error(real_m, predicted_m)),
    }


def permutation_importances(
    pipeline: Pipeline,
    X: pd.DataFrame,
    y_m: np.ndarray,
    n_repeats: int,
    random_state: int,
) -> pd.DataFrame:
    """Permutation importance: mean and std over repeats of the drop in R2 when one feature's
    column is shuffled (the others left intact).

    All permuted copies are stacked and predicted in one call: a 300-tree forest costs ~15 ms
    per predict call almost whatever the row count, so this is tens of times cheaper than one
    call per (feature, repeat) as in sklearn.inspection.permutation_importance. Same
    definition, own random stream (numpy Generator seeded with ``random_state``).
    """
    rng = np.random.default_rng(random_state)
    values = X.to_numpy(dtype=float)
    n_rows, n_features = values.shape
    baseline = r2_score(y_m, pipeline.predict(X))
    permuted = np.tile(values, (n_features, n_repeats, 1, 1))  # [feature, repeat, row, column]
    for j in range(n_features):
        for r in range(n_repeats):
            permuted[j, r, :, j] = values[rng.permutation(n_rows), j]
    stacked = pd.DataFrame(permuted.reshape(-1, n_features), columns=X.columns)
    predictions = pipeline.predict(stacked).reshape(n_features, n_repeats, n_rows)
    r2_decrease = np.array([[baseline - r2_score(y_m, predictions[j, r])
                             for r in range(n_repeats)] for j in range(n_features)])
    return pd.DataFrame({"feature": list(X.columns), "value": r2_decrease.mean(axis=1),
                         "std": r2_decrease.std(axis=1)})


def _model_importances(tuned: Tuned, X_test: pd.DataFrame, y_test_m: np.ndarray,
                       random_state: int) -> pd.DataFrame:
    """Rows of importances.csv for one model (see :func:`write_window_fit` for the kinds)."""
    regressor = tuned.pipeline[-1]
    features = list(X_test.columns)
    frames = []
    if tuned.model_name == "ridge":
        frames.append(pd.DataFrame({"feature": features, "kind": "coefficient",
                                    "value": regressor.coef_, "std": np.nan}))
    else:
        per_tree = np.array([tree.feature_importances_ for tree in regressor.estimators_])
        frames.append(pd.DataFrame({"feature": features, "kind": "impurity",
                                    "value": regressor.feature_importances_,
                                    "std": per_tree.std(axis=0)}))
    permutation = permutation_importances(tuned.pipeline, X_test, y_test_m,
                                          PERMUTATION_REPEATS, random_state)
    frames.append(permutation.assign(kind="permutation"))
    table = pd.concat(frames, ignore_index=True).assign(model=tuned.model_name)
    return table[IMPORTANCE_COLUMNS]


# ----------------------------------------------------------------------------------------------
# One window
# ----------------------------------------------------------------------------------------------

@dataclass
class WindowFit:
    """Everything fitted for one window, as plain data (one attribute per artifact)."""

    metrics: dict
    predictions: pd.DataFrame
    importances: pd.DataFrame
    subsets: pd.DataFrame


def fit_window(
    drops: pd.DataFrame,
    features: pd.DataFrame,
    window_s: float,
    models_config: Mapping,
    subset_modes: Sequence[str] = SUBSET_MODES,
    feature_columns: Sequence[str] = FEATURE_COLUMNS,
) -> WindowFit:
    """Fit Ridge and Random Forest on the features of one window (T_MAX = window_s).

    Steps: included drops only; seed-``split_seed`` train/test split; grid search of each
    model on the training drops; scores, predictions of every drop, importances; then the
    feature-subset study of ``models_config["subsets"]`` in each of ``subset_modes``:
    ``fixed_hyperparameters`` refits each subset with the same split and the all-feature best
    hyperparameters (the paper's way: same split, same hyperparameters),
    ``retuned`` runs the whole grid search again on the subset. An empty ``subset_modes``
    skips the study (subsets table with its columns and no rows): the workflow runs it at the
    main window only, where the paper reports it, because a re-tuned subset costs as much as
    the window's own Random Forest search.
    """
    unknown_modes = sorted(set(subset_modes) - set(SUBSET_MODES))
    if unknown_modes:
        raise ValueError(f"unknown subset modes {unknown_modes}; expected some of {SUBSET_MODES}")
    feature_columns = list(feature_columns)
    random_state = int(models_config["random_state"])
    table = window_table(drops, features, window_s, feature_columns).set_index("drop_id")
    bed_of_drop = table["bed_id"].to_dict() if "bed_id" in table else None
    by_bed = bed_of_drop is not None and beds_shared_by_several(list(bed_of_drop.values()))
    train_ids, test_ids = split_drop_ids(table.index, float(models_config["test_fraction"]),
                                         int(models_config["split_seed"]), bed_of_drop)
    train, test = table.loc[train_ids], table.loc[test_ids]
    train_beds = train["bed_id"].to_numpy() if bed_of_drop is not None else None
    y_train, y_test = train[LABEL_COLUMN].to_numpy(), test[LABEL_COLUMN].to_numpy()
    grids = hyperparameter_grids(models_config)
    LOG.info("window %.4f s: %d training and %d test drops", window_s, len(train), len(test))

    tuned: dict[str, Tuned] = {}
    model_metrics: dict[str, dict] = {}
    prediction_frames, importance_frames = [], []
    for name in MODEL_KEYS:
        tuned[name] = tuned_model = tune(name, train[feature_columns], y_train, grids[name],
                                         models_config, train_beds)
        predicted_train = tuned_model.pipeline.predict(train[feature_columns])
        predicted_test = tuned_model.pipeline.predict(test[feature_columns])
        residual_test = normalised_residual(predicted_test, y_test)
        model_metrics[name] = {
            "best_params": json_ready(tuned_model.best_params),
            "cv_r2_mean": tuned_model.cv_r2_mean,
            "cv_r2_std": tuned_model.cv_r2_std,
            "train_r2": float(r2_score(y_train, predicted_train)),
            **error_scores(y_test, predicted_test),
            "fraction_within_10pct": fraction_within_band(residual_test),
        }
        for split_name, part, predicted in (("train", train, predicted_train),
                                            ("test", test, predicted_test)):
            prediction_frames.append(pd.DataFrame({
                "drop_id": part.index.to_numpy(),
                "density_kg_m3": part["density_kg_m3"].to_numpy(),
                "split": split_name,
                "model": name,
                "real_m": part[LABEL_COLUMN].to_numpy(),
                "predicted_m": predicted,
                "normalised_residual": normalised_residual(predicted, part[LABEL_COLUMN]),
            }).sort_values("drop_id"))
        importance_frames.append(_model_importances(tuned_model, test[feature_columns], y_test,
                                                    random_state))

    subsets = _subset_study(train, test, y_train, y_test, feature_columns, grids, tuned,
                            models_config, subset_modes, train_beds)
    predictions = pd.concat(prediction_frames, ignore_index=True)  # model, train|test, drop_id
    metrics = {
        "window_s": float(window_s),
        "n_train": int(len(train)),
        "n_test": int(len(test)),
        "beds": int(table["bed_id"].nunique()) if bed_of_drop is not None else 1,
        "split": "by bed" if by_bed else "by drop",
        "features": feature_columns,
        "models": model_metrics,
    }
    return WindowFit(metrics, predictions[PREDICTION_COLUMNS],
                     pd.concat(importance_frames, ignore_index=True), subsets)


def _subset_study(train, test, y_train, y_test, feature_columns, grids, tuned, models_config,
                  modes, train_beds=None) -> pd.DataFrame:
    """Rows of subsets.csv: one per subset x model x mode."""
    subsets = {name: list(columns)
               for name, columns in dict(models_config.get("subsets") or {}).items()}
    for subset_name, columns in subsets.items():
        unknown = sorted(set(columns) - set(feature_columns))
        if unknown or not columns:
            raise ValueError(f"subset {subset_name!r}: unknown or no feature columns {unknown}")
    rows = []
    for subset_name, columns in subsets.items():
        for name in MODEL_KEYS:
            for mode in modes:
                if columns == feature_columns:
                    # The full feature list: both modes are the all-feature fit itself.
                    fitted = tuned[name]
                else:
                    grid = (grids[name] if mode == "retuned"
                            else {k: [v] for k, v in tuned[name].best_params.items()})
                    fitted = tune(name, train[columns], y_train, grid, models_config, train_beds)
                rows.append({
                    "subset": subset_name,
                    "features": "+".join(columns),
                    "model": name,
                    "mode": mode,
                    "cv_r2_mean": fitted.cv_r2_mean,
                    **error_scores(y_test, fitted.pipeline.predict(test[columns])),
                    "cv_r2_std": fitted.cv_r2_std,
                    "hyperparameters": json.dumps(json_ready(fitted.best_params), sort_keys=True),
                })
    return pd.DataFrame(rows, columns=SUBSET_COLUMNS)


def json_ready(params: Mapping) -> dict:
    """Hyperparameters as JSON-native values (numpy scalars -> int/float, None stays null)."""
    return {k: (v.item() if isinstance(v, np.generic) else v) for k, v in params.items()}


# ----------------------------------------------------------------------------------------------
# Artifacts
# ----------------------------------------------------------------------------------------------

def write_csv(path: str | Path, table: pd.DataFrame) -> None:
    """Write a table atomically (full float precision, no index)."""
    with atomic_path(path) as tmp:
        table.to_csv(tmp, index=False)


def write_window_fit(fit: WindowFit, metrics: str | Path, predictions: str | Path,
                     importances: str | Path, subsets: str | Path) -> None:
    """Write the four artifacts of one window.

    * metrics.json: {"window_s", "n_train", "n_test", "features", "models": {"ridge": {...},
      "random_forest": {...}}} with per model best_params, cv_r2_mean, cv_r2_std, train_r2,
      test_r2, test_mae_m, test_rmse_m, fraction_within_10pct.
    * predictions.csv: drop_id, density_kg_m3, split (train|test), model, real_m, predicted_m,
      normalised_residual = (predicted - real) / real; every drop of both splits, both models.
    * importances.csv: model, feature, kind, value, std. Kinds: ``coefficient`` (Ridge, m per
      standard deviation of the feature; std empty), ``impurity`` (RF mean decrease in
      impurity, sums to 1; std over trees), ``permutation`` (mean drop of test R2 over
      20 shuffles; std over shuffles).
    * subsets.csv: subset, features ('+'-joined), model, mode (fixed_hyperparameters|retuned),
      cv_r2_mean, test_r2, test_mae_m, test_rmse_m, then cv_r2_std and hyperparameters (JSON).
    """
    write_json(metrics, fit.metrics)
    write_csv(predictions, fit.predictions)
    write_csv(importances, fit.importances)
    write_csv(subsets, fit.subsets)


def collect_sweep(metrics_paths: Iterable[str | Path]) -> pd.DataFrame:
    """sweep.csv rows (one per window x model) read from each window's metrics.json,
    so the sweep reports exactly the numbers of the per-window fits."""
    rows = []
    for path in metrics_paths:
        metrics = read_json(path)
        for name in MODEL_KEYS:
            scores = metrics["models"][name]
            rows.append({"window_s": float(metrics["window_s"]), "model": name,
                         **{column: scores[column] for column in SWEEP_COLUMNS[2:]}})
    sweep = pd.DataFrame(rows, columns=SWEEP_COLUMNS)
    if sweep.duplicated(["window_s", "model"]).any():
        raise ValueError("the same window appears twice among the metrics files")
    return sweep.sort_values(["window_s", "model"], ignore_index=True)


def write_sweep(path: str | Path, sweep: pd.DataFrame) -> None:
    """Write sweep.csv: window_s, model, cv_r2_mean, cv_r2_std, test_r2, test_mae_m, test_rmse_m."""
    write_csv(path, sweep[SWEEP_COLUMNS])
