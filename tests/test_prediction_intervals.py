"""Prediction intervals (learning/prediction_intervals.py) on data whose intervals are worked out
here: the conformal quantile of hand-made residuals, Meinshausen's weights of a one-tree forest,
the Gaussian process's mean +- z sd, Wilson's interval, and the coverage table's counts."""
import json
import math

import numpy as np
import pandas as pd
import pytest
from sklearn.linear_model import LinearRegression
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import StandardScaler

from penetration.config import _fill_defaults, load_schema
from penetration.learning import models
from penetration.learning import prediction_intervals as pi
from penetration.vocabulary import ALL_MODEL_KEYS, FEATURE_COLUMNS, FURTHER_MODEL_KEYS, LABEL_COLUMN

pytestmark = pytest.mark.unit


def settings(levels=(0.9, 0.5), calibration=0.25, folds=4, seed=3) -> pi.IntervalSettings:
    return pi.IntervalSettings(tuple(levels), calibration, folds, seed, 1, 2, 7, 30.0, 200, 0.95)


def linear_table(n: int, seed: int = 0, noise: float = 1e-3) -> pd.DataFrame:
    """d_pen = 0.01 + 0.5 (y - 0.1) plus uniform noise; the other five features noise."""
    rng = np.random.default_rng(seed)
    table = pd.DataFrame(rng.normal(size=(n, len(FEATURE_COLUMNS))), columns=FEATURE_COLUMNS)
    table["y_m"] = 0.1 + 0.01 * rng.uniform(-1, 1, n)
    table[LABEL_COLUMN] = 0.01 + 0.5 * (table["y_m"] - 0.1) + rng.uniform(-noise, noise, n)
    table["density_kg_m3"] = rng.uniform(10, 45, n)
    table.index = pd.Index(np.arange(n), name="drop_id")
    return table


def linear_pipeline() -> Pipeline:
    return Pipeline([("scaler", StandardScaler()), ("model", LinearRegression())])


def test_split_conformal_half_width_is_the_calibration_residuals_quantile():
    """The split interval is prediction +- the ceil((n+1) c)-th smallest absolute residual of the
    calibration drops, the model fitted on the others: worked out here from the seeded split."""
    table = linear_table(41)
    s = settings(calibration=0.5)
    fitted = pi.IntervalModel("ridge", linear_pipeline(), s).fit(table[FEATURE_COLUMNS], table[LABEL_COLUMN].to_numpy())
    order = np.random.default_rng(s.seed).permutation(41)
    n_cal = round(0.5 * 41)
    calibration, proper = order[:n_cal], order[n_cal:]
    own = linear_pipeline().fit(table[FEATURE_COLUMNS].iloc[proper], table[LABEL_COLUMN].iloc[proper])
    residuals = np.sort(np.abs(table[LABEL_COLUMN].iloc[calibration] - own.predict(table[FEATURE_COLUMNS].iloc[calibration])))
    targets = linear_table(5, seed=9)
    interval = fitted.predict(targets[FEATURE_COLUMNS])["split_conformal"]
    np.testing.assert_allclose(interval.predicted_m, own.predict(targets[FEATURE_COLUMNS]), rtol=0, atol=1e-15)
    for j, level in enumerate(s.confidence_levels):
        half = residuals[math.ceil((n_cal + 1) * level) - 1]
        np.testing.assert_allclose(interval.upper_m[:, j] - interval.predicted_m, half, rtol=1e-12)
        np.testing.assert_allclose(interval.predicted_m - interval.lower_m[:, j], half, rtol=1e-12)


def test_cv_plus_point_is_the_model_on_all_training_drops_and_intervals_nest():
    table = linear_table(40, seed=1)
    fitted = pi.IntervalModel("ridge", linear_pipeline(), settings()).fit(table[FEATURE_COLUMNS],
                                                                          table[LABEL_COLUMN].to_numpy())
    targets = linear_table(6, seed=4)
    # Ridge has no interval of its own: split conformal and CV+ only.
    assert set(fitted.predict(targets[FEATURE_COLUMNS])) == {"split_conformal", "cv_plus"}
    interval = fitted.predict(targets[FEATURE_COLUMNS])["cv_plus"]
    whole = linear_pipeline().fit(table[FEATURE_COLUMNS], table[LABEL_COLUMN])
    np.testing.assert_allclose(interval.predicted_m, whole.predict(targets[FEATURE_COLUMNS]), rtol=0, atol=1e-15)
    # The 90 % interval holds the 50 % one, and both hold the point here (a nearly exact model).
    assert (interval.lower_m[:, 0] <= interval.lower_m[:, 1]).all()
    assert (interval.upper_m[:, 1] <= interval.upper_m[:, 0]).all()
    assert (interval.lower_m[:, 1] <= interval.predicted_m).all() and (interval.predicted_m <= interval.upper_m[:, 1]).all()
    # The noise is uniform in +-1 mm: a 90 % interval of a good model is ~1.8 mm wide.
    width = interval.upper_m[:, 0] - interval.lower_m[:, 0]
    assert 1.2e-3 < width.mean() < 2.6e-3


def test_weighted_quantiles_by_hand():
    values = np.array([3.0, 1.0, 2.0, 4.0])
    weights = np.array([[0.25, 0.25, 0.25, 0.25], [0.0, 0.5, 0.5, 0.0], [1 / 3, 0, 1 / 3, 1 / 3]])
    q = pi.weighted_quantiles(values, weights, [0.1, 0.5, 0.51, 1.0])
    # Sorted 1, 2, 3, 4 with cumulative weights (.25 .5 .75 1), (.5 1 1 1), (0 1/3 2/3 1).
    np.testing.assert_array_equal(q, [[1, 2, 3, 4], [1, 1, 2, 2], [2, 3, 3, 4]])


def test_quantile_forest_weights_of_a_single_tree_are_its_leaf_shares():
    """One tree, no bootstrap: a target's weight is 1/(leaf size) on the training drops of its
    leaf and 0 elsewhere; the native interval of such a forest spans its leaf's labels."""
    table = linear_table(40, seed=2)
    pipeline = models.make_pipeline("random_forest", 0)
    pipeline.set_params(model__n_estimators=1, model__bootstrap=False, model__max_depth=2)
    pipeline.fit(table[FEATURE_COLUMNS], table[LABEL_COLUMN])
    targets = linear_table(4, seed=5)
    weights = pi.quantile_forest_weights(pipeline, table[FEATURE_COLUMNS], targets[FEATURE_COLUMNS])
    leaves = pipeline[-1].apply(pipeline[:-1].transform(table[FEATURE_COLUMNS]))[:, 0]
    target_leaves = pipeline[-1].apply(pipeline[:-1].transform(targets[FEATURE_COLUMNS]))[:, 0]
    for row, leaf in zip(weights, target_leaves):
        members = leaves == leaf
        np.testing.assert_allclose(row[members], 1 / members.sum())
        assert (row[~members] == 0).all()
    fitted = pi.IntervalModel("random_forest", pipeline, settings(folds=3)).fit(
        table[FEATURE_COLUMNS], table[LABEL_COLUMN].to_numpy())
    native = fitted.predict(targets[FEATURE_COLUMNS])["native"]
    for k, leaf in enumerate(target_leaves):
        labels = np.sort(table[LABEL_COLUMN].to_numpy()[leaves == leaf])
        assert labels[0] <= native.lower_m[k, 0] <= native.upper_m[k, 0] <= labels[-1]
        np.testing.assert_allclose(native.predicted_m[k], labels.mean(), rtol=1e-12)


def test_gaussian_process_interval_is_mean_plus_minus_z_sd():
    table = linear_table(40, seed=3)
    pipeline = models.make_pipeline("gaussian_process", 0).set_params(model__length_scales="per_feature")
    fitted = pi.IntervalModel("gaussian_process", pipeline, settings(folds=3)).fit(
        table[FEATURE_COLUMNS], table[LABEL_COLUMN].to_numpy())
    targets = linear_table(4, seed=6)
    native = fitted.predict(targets[FEATURE_COLUMNS])["native"]
    mean, sd = fitted.full[-1].predict(fitted.full[:-1].transform(targets[FEATURE_COLUMNS]), return_std=True)
    # One length scale per feature, fitted: y_m matters, the five noise features are switched off.
    scales = fitted.full[-1].regressor_.kernel_.k1.k2.length_scale
    assert scales.shape == (len(FEATURE_COLUMNS),)
    assert scales[FEATURE_COLUMNS.index("y_m")] < min(np.delete(scales, FEATURE_COLUMNS.index("y_m")))
    for j, level in enumerate((0.9, 0.5)):
        z = {0.9: 1.6448536269514722, 0.5: 0.6744897501960817}[level]
        np.testing.assert_allclose(native.upper_m[:, j], mean + z * sd, rtol=1e-12)
        np.testing.assert_allclose(native.lower_m[:, j], mean - z * sd, rtol=1e-12)


def test_wilson_interval_by_hand():
    # 9 of 10 at 95 %: p = 0.9, z = 1.95996; centre (0.9 + z^2/20) / (1 + z^2/10).
    low, high = pi.wilson_interval(9, 10)
    assert low == pytest.approx(0.5958, abs=1e-4) and high == pytest.approx(0.9821, abs=1e-4)
    assert pi.wilson_interval(0, 5)[0] == 0.0 and pi.wilson_interval(5, 5)[1] == 1.0
    assert all(math.isnan(v) for v in pi.wilson_interval(0, 0))


def test_outside_range_flags_any_feature_beyond_the_training_span():
    train = linear_table(10)
    targets = train.iloc[:3].copy()
    targets.iloc[1, FEATURE_COLUMNS.index("dx_m")] = train["dx_m"].max() + 1e-9
    targets.iloc[2, FEATURE_COLUMNS.index("y_m")] = train["y_m"].min() - 1e-9
    assert pi.outside_range(train[FEATURE_COLUMNS], targets[FEATURE_COLUMNS]).tolist() == [False, True, True]


def test_coverage_table_counts_by_hand():
    rows = []
    # Four drops; drop 3 outside its range. Real 1 mm; intervals of 2 mm around 1, 1, 4, 1 mm (drop 2 missed).
    for drop_id, centre, flag in ((0, 1e-3, False), (1, 1e-3, False), (2, 4e-3, False), (3, 1e-3, True)):
        rows.append({"set": "test", "repeat": 0, "drop_id": drop_id, "density_kg_m3": 10.0 + drop_id,
                     "model": "ridge", "method": "cv_plus", "confidence": 0.9, "real_m": 1e-3,
                     "predicted_m": centre, "lower_m": centre - 1e-3, "upper_m": centre + 1e-3,
                     "covered": abs(centre - 1e-3) <= 1e-3, "outside_training_range": flag})
    statistics = pd.DataFrame({"density_kg_m3": [10.0, 20.0], "quantity": LABEL_COLUMN, "n": 5, "mean": 0.0,
                               "sd": [1e-3, 1e-3]})
    table = pi.coverage_table(pd.DataFrame(rows), statistics)
    row = table.iloc[0]
    assert row["n_drops"] == 4 and row["coverage"] == 0.75
    assert (row["coverage_low"], row["coverage_high"]) == pi.wilson_interval(3, 4)
    assert row["mean_width_m"] == pytest.approx(2e-3)
    # Floor 2 x 1.645 x 1 mm: width / floor = 2 / 3.29.
    assert row["median_width_over_noise_floor"] == pytest.approx(2 / (2 * 1.6448536269514722))
    assert row["outside_training_range_fraction"] == 0.25
    assert row["coverage_inside_range"] == pytest.approx(2 / 3) and row["coverage_outside_range"] == 1.0
    without = pi.coverage_table(pd.DataFrame(rows), None)
    assert math.isnan(without.iloc[0]["median_width_over_noise_floor"])


def test_noise_floor_width_interpolates_sigma():
    statistics = pd.DataFrame({"density_kg_m3": [10.0, 30.0], "quantity": LABEL_COLUMN, "n": 3, "mean": 0.0,
                               "sd": [1e-3, 3e-3]})
    # sigma^2 interpolated linearly: at 20 kg/m^3 (1 + 9) / 2 mm^2.
    width = pi.noise_floor_width_m([20.0], 0.68, statistics)
    assert width[0] == pytest.approx(2 * 0.994457883 * math.sqrt(5e-6), rel=1e-8)


def test_too_few_calibration_drops_are_refused_by_name():
    table = linear_table(6)
    with pytest.raises(ValueError, match="'prediction_intervals.calibration_fraction': 0.05 leaves 0 of 6"):
        pi.IntervalModel("ridge", linear_pipeline(), settings(levels=(0.5,), calibration=0.05)).fit(
            table[FEATURE_COLUMNS], table[LABEL_COLUMN].to_numpy())
    # 90 % needs 9 calibration drops: 8 of 32 are too few, 9 of 36 enough.
    with pytest.raises(ValueError, match="leaves 8 of 32 training drops to calibrate; the 90% level needs 9"):
        pi.IntervalModel("ridge", linear_pipeline(), settings()).fit(
            linear_table(32)[FEATURE_COLUMNS], linear_table(32)[LABEL_COLUMN].to_numpy())
    pi.IntervalModel("ridge", linear_pipeline(), settings()).fit(
        linear_table(36)[FEATURE_COLUMNS], linear_table(36)[LABEL_COLUMN].to_numpy())
    with pytest.raises(ValueError, match="'prediction_intervals.cv_plus_folds': 8 folds of 6 training drops"):
        pi.IntervalModel("ridge", linear_pipeline(), settings(levels=(0.5,), folds=8)).fit(
            table[FEATURE_COLUMNS], table[LABEL_COLUMN].to_numpy())


def test_a_refitted_model_that_differs_from_the_shipped_predictions_is_refused():
    test = linear_table(3)
    predictions = {name: test[LABEL_COLUMN].to_numpy() for name in ("ridge", "random_forest")}
    shipped = pd.concat([pd.DataFrame({"drop_id": test.index, "model": name, "split": "test",
                                       "predicted_m": test[LABEL_COLUMN].to_numpy()})
                         for name in ("ridge", "random_forest")])
    assert pi.check_paper_predictions(test, predictions, shipped)
    predictions["random_forest"] = predictions["random_forest"] + 1e-12
    with pytest.raises(ValueError, match="random_forest: the refitted model's test predictions differ"):
        pi.check_paper_predictions(test, predictions, shipped)


def test_every_model_of_the_vocabulary_has_a_pipeline_and_a_default_grid():
    config = {"models": {}}
    _fill_defaults(config, load_schema())
    config["models"].update(ridge_alpha=[1.0], random_forest={"n_estimators": [10], "max_depth": [2],
                                                             "min_samples_leaf": [1]})
    grids = models.hyperparameter_grids(config["models"])
    assert set(grids) == set(ALL_MODEL_KEYS) == set(models.REGRESSORS)
    table = linear_table(30)
    for name in FURTHER_MODEL_KEYS:
        params = {key: values[0] for key, values in grids[name].items()}
        pipeline = models.make_pipeline(name, 0).set_params(**{f"model__{k}": v for k, v in params.items()})
        predicted = pipeline.fit(table[FEATURE_COLUMNS], table[LABEL_COLUMN]).predict(table[FEATURE_COLUMNS])
        assert np.isfinite(predicted).all()
        json.dumps(models.json_ready(params))  # every grid value is a plain JSON value
    assert grids["gaussian_process"] == {"length_scales": ["shared", "per_feature"]}
