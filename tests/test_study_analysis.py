"""A study's dataset, comparison, impact scaling and generated TeX, on trajectories and drops
whose answers are known by construction (free fall, an exact power law)."""
from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from penetration.analysis import features as feat
from penetration.analysis import study_dataset
from penetration.learning import impact_scaling, study_comparison
from penetration.publish import report, study_report
from penetration.vocabulary import FEATURE_COLUMNS, LABEL_COLUMN

pytestmark = pytest.mark.unit

G = 9.81
DT = 5e-4


def free_fall(y0=0.2, duration=0.3, x0=0.05):
    t = np.arange(0, duration + DT / 2, DT)
    return pd.DataFrame({"step": np.arange(len(t)), "time_s": t, "x_m": x0, "y_m": y0 - G * t**2 / 2,
                         "vx_m_s": 0.0, "vy_m_s": -G * t, "omega_rad_s": 0.0})


def test_the_reference_gap_window_starts_when_the_intruder_falls_past_the_paper_gap():
    assert study_dataset.window_shift_s(0.001, 0.001, G) == 0
    assert math.isclose(study_dataset.window_shift_s(0.041, 0.001, G), math.sqrt(2 * 0.04 / G))
    assert math.isnan(study_dataset.window_shift_s(0.0005, 0.001, G))
    stop = {"intruder_y0_m": 0.15, "intruder_radius_m": 0.01}
    assert math.isclose(study_dataset.release_gap_m(stop, {"y_sup_m": 0.1}), 0.04)


def test_a_shifted_free_fall_has_the_features_of_a_fall_from_the_shift():
    traj = free_fall()
    shift = 0.0903  # not a multiple of the output interval
    seen = study_dataset.shifted_trajectory(traj, shift, DT)
    assert seen["time_s"].iloc[0] == 0 and np.allclose(np.diff(seen["time_s"]), DT)
    values = feat.window_features(seen, 0.05)
    # Linear interpolation of y = y0 - g t^2/2 errs by at most g dt^2 / 8.
    assert abs(values["y_m"] - (0.2 - G * (shift + 0.05) ** 2 / 2)) <= G * DT**2 / 8 + 1e-15
    assert math.isclose(values["vy_m_s"], -G * (shift + 0.05), rel_tol=1e-12)
    assert math.isclose(values["ay_early_m_s2"], -G, rel_tol=1e-9)
    assert values["dx_m"] == 0
    assert study_dataset.shifted_trajectory(traj, 0.0, DT) is traj


def _plan_rows(gaps, densities):
    rows = []
    for i, (gap, rho) in enumerate((g, r) for g in gaps for r in densities):
        rows.append({"drop_id": i, "study_key": f"gap_{gap}__rho_{rho:.3f}", "level_gap": gap, "level_rho": rho,
                     "density_key": f"{rho:.3f}", "release_x_offset_m": 0.0, "drop_folder": f"store/drops/d{i}",
                     "bed_folder": "bed", "in_campaign": i == 0})
    return rows


def test_the_study_dataset_has_both_origins_and_they_agree_at_the_reference_gap(tmp_path):
    config = {"simulation": {"gravity_m_s2": G, "output_interval_s": DT},
              "features": {"windows_s": [0.05], "main_window_s": 0.05, "early_subwindow_fraction": [0.6, 0.8],
                           "late_subwindow_fraction": [0.8, 1.0], "free_fall_tolerance_m": 1e-6},
              "drop": {"capped_drops": "exclude"}}
    y_sup, radius = 0.1, 0.01
    rows = _plan_rows([0.001, 0.02], [20.0])
    trajectories, stops = {}, {}
    for row in rows:
        y0 = y_sup + radius + row["level_gap"]
        trajectories[row["drop_folder"]] = free_fall(y0)
        stops[row["drop_folder"]] = {"density_kg_m3": 20.0, "stop_reason": "slowed", "blocks_run": 6,
                                     "last_block_mean_speed_m_s": 0.0, "intruder_x0_m": 0.05, "intruder_y0_m": y0,
                                     "intruder_radius_m": radius, "wall_time_s": 1.0}
    grains = pd.DataFrame({"id": [1], "x_m": [0.05], "y_m": [y_sup - 0.001], "radius_m": [0.001]})
    beds = {"bed": (grains, {"y_sup_m": y_sup})}
    factors = [{"label": "gap", "key": "drop.gap_m"}, {"label": "rho", "key": "density_kg_m3"}]
    drops, features, summary = study_dataset.build(rows, trajectories, stops, beds, config, 0.001, factors)
    assert list(drops["study_key"]) == [r["study_key"] for r in rows]
    assert np.allclose(drops["release_gap_m"], [0.001, 0.02])
    assert np.allclose(drops["window_shift_s"], [0.0, math.sqrt(2 * 0.019 / G)])
    # The lowest point at the deepest (here: last) row, above the bottom wall at y = 0.
    assert np.allclose(drops["floor_clearance_m"], [y_sup + gap - G * 0.3**2 / 2 for gap in (0.001, 0.02)])
    assert summary["factors"] == factors and summary["in_campaign"] == 1
    at_paper = features[features["drop_id"] == 0].set_index("window_origin")[FEATURE_COLUMNS]
    assert (at_paper.loc["release"] == at_paper.loc["reference_gap"]).all()
    higher = features[features["drop_id"] == 1].set_index("window_origin")
    # From the reference gap the higher drop is seen from the moment it passes the paper's
    # release height, with the speed it has gained: 50 ms later it is that much lower.
    speed = G * math.sqrt(2 * 0.019 / G)
    expected = y_sup + radius + 0.001 - speed * 0.05 - G * 0.05**2 / 2
    assert math.isclose(higher.loc["reference_gap", "y_m"], expected, abs_tol=G * DT**2 / 8)
    assert math.isclose(higher.loc["release", "y_m"], y_sup + radius + 0.02 - G * 0.05**2 / 2, abs_tol=1e-12)


def _power_law_drops(a=0.5, b=1 / 3, prefactor=0.05, grain=30.0, radius=0.01):
    rows = []
    for gap in (0.001, 0.01, 0.04, 0.1):
        for rho in (10.0, 20.0, 30.0, 45.0):
            d = 0.01
            for _ in range(200):  # d = A r^a (h + d)^b, a fixed point
                d = prefactor * (rho / grain) ** a * (gap + d) ** b
            rows.append({"drop_id": len(rows), "density_kg_m3": rho, "level_gap": gap, "release_gap_m": gap,
                         LABEL_COLUMN: d - radius, "contact_time_geometric_s": math.sqrt(2 * gap / G),
                         "impact_speed_m_s": math.sqrt(2 * G * gap)})
    drops = pd.DataFrame(rows)
    # t_stop = 3 d / v0 exactly.
    d = drops[LABEL_COLUMN] + radius
    drops["time_of_max_penetration_s"] = drops["contact_time_geometric_s"] + 3 * d / drops["impact_speed_m_s"]
    return drops


def test_an_exact_power_law_gives_back_its_exponents_with_intervals_around_them():
    drops = _power_law_drops()
    fit = impact_scaling.scaling_fit(drops, 30.0, 0.01, resamples=200, seed=1, confidence=0.95)
    assert math.isclose(fit["density_ratio_exponent"], 0.5, abs_tol=1e-9)
    assert math.isclose(fit["drop_distance_exponent"], 1 / 3, abs_tol=1e-9)
    assert math.isclose(fit["prefactor_m"], 0.05, rel_tol=1e-9) and fit["r2"] > 1 - 1e-12
    assert fit["density_ratio_low"] <= 0.5 + 1e-9 and fit["density_ratio_high"] >= 0.5 - 1e-9
    exponents = impact_scaling.group_exponents(drops, "level_gap", 30.0, 0.01, resamples=50, seed=1, confidence=0.95)
    per_gap = exponents[exponents["exponent_of"] == "density_ratio"]
    assert len(per_gap) == 4
    # At one gap, H = h + d still grows with d, so the density exponent alone is a little above a.
    assert (per_gap["exponent"] > 0.5).all() and (per_gap["exponent"] < 0.8).all()
    stopping = impact_scaling.stopping_times(drops, "level_gap", 0.01)
    assert np.allclose(stopping["stop_ratio_mean"], 3.0) and list(stopping["n"]) == [4] * 4


def test_a_drop_above_the_surface_cannot_be_fitted_in_log():
    drops = _power_law_drops()
    drops.loc[0, LABEL_COLUMN] = -0.02
    with pytest.raises(ValueError, match="stays above y_sup"):
        impact_scaling.scaling_fit(drops, 30.0, 0.01, resamples=10, seed=1, confidence=0.95)


def test_level_statistics_give_means_standard_errors_and_z_against_the_chaos_floor():
    table = pd.DataFrame({"drop_id": range(6), "level_gap": [0.001] * 3 + [0.01] * 3,
                          LABEL_COLUMN: [0.010, 0.012, 0.014, 0.020, 0.022, 0.024],
                          **{column: np.arange(6.0) for column in FEATURE_COLUMNS}})
    floor = study_comparison.chaos_floor({"available": True, "pooled_label_sd_m": 0.0015,
                                          "features": {"y_m": {"pooled_within_sd": 2.0}}})
    rows = study_comparison.level_statistics(table, ["gap"], floor, "release").set_index(["level", "quantity"])
    label = rows.loc[(0.01, LABEL_COLUMN)]
    assert label["n"] == 3 and math.isclose(label["mean"], 0.022) and math.isclose(label["sd"], 0.002)
    assert math.isclose(label["se"], 0.002 / math.sqrt(3))
    assert math.isclose(label["z_chaos"], 0.010 / (0.0015 * math.sqrt(2 / 3)))
    assert math.isnan(rows.loc[(0.001, LABEL_COLUMN), "z_chaos"])  # the reference level itself
    assert math.isnan(rows.loc[(0.01, "vx_m_s"), "z_chaos"])  # no floor for vx given
    assert study_comparison.chaos_floor({"available": False}) == {}


def _replicate_table():
    """Two time steps x two densities; replicates: 3, 3, 2, 1 drops (the last cell alone)."""
    cells = [(1e-6, 10.0, [0.010, 0.012, 0.014]), (2e-6, 10.0, [0.013, 0.015, 0.017]),
             (1e-6, 45.0, [0.060, 0.064]), (2e-6, 45.0, [0.070])]
    rows = []
    for dt, rho, labels in cells:
        for k, label in enumerate(labels):
            rows.append({"level_dt": dt, "level_rho": rho, "cell": f"dt_{dt:g}__rho_{rho:g}", LABEL_COLUMN: label,
                         **{column: float(k) for column in FEATURE_COLUMNS}})
    return pd.DataFrame(rows).assign(drop_id=lambda t: range(len(t)))


def test_a_cell_is_a_drop_key_without_its_release_shift():
    assert study_comparison.cell_key("dt_1e-06__rho_10.000__dx_-0.75um") == "dt_1e-06__rho_10.000"
    assert study_comparison.cell_key("gap_0.01__rho_27.125") == "gap_0.01__rho_27.125"


def test_cells_compare_as_ensembles_against_the_base_level_with_the_others_alike():
    cells = study_comparison.cell_statistics(_replicate_table(), ["dt", "rho"], "release")
    label = cells[cells["quantity"] == LABEL_COLUMN].set_index("cell")
    assert list(label.index) == ["dt_1e-06__rho_10", "dt_2e-06__rho_10", "dt_1e-06__rho_45", "dt_2e-06__rho_45"]
    assert list(label["n"]) == [3, 3, 2, 1] and math.isclose(label.loc["dt_2e-06__rho_10", "mean"], 0.015)
    assert math.isclose(label.loc["dt_1e-06__rho_45", "sd"], 0.004 / math.sqrt(2))
    assert math.isnan(label.loc["dt_2e-06__rho_45", "se"])
    floor = {LABEL_COLUMN: 0.001}
    differences = study_comparison.cell_differences(cells, ["dt", "rho"], {"dt": 1e-6}, floor)
    at10 = differences[differences["quantity"] == LABEL_COLUMN].set_index("cell").loc["dt_2e-06__rho_10"]
    se = 0.002 / math.sqrt(3)
    assert at10["reference_cell"] == "dt_1e-06__rho_10" and math.isclose(at10["difference"], 0.003)
    assert math.isclose(at10["z"], 0.003 / math.hypot(se, se)) and at10["means_agree"]  # z = 1.84
    assert math.isclose(at10["sd_ratio"], 1.0) and at10["spreads_alike"]
    assert math.isclose(at10["z_chaos"], 0.003 / (0.001 * math.sqrt(2 / 3)))
    at45 = differences[differences["quantity"] == LABEL_COLUMN].set_index("cell").loc["dt_2e-06__rho_45"]
    assert math.isnan(at45["z"]) and math.isclose(at45["z_chaos"], 0.008 / (0.001 * math.sqrt(1 + 1 / 2)))
    # A reference level the study does not have: its smallest level instead.
    assert set(study_comparison.cell_differences(cells, ["dt", "rho"], {"dt": 5e-7}, floor)["reference_level"]) == {1e-6}
    pooled = study_comparison.pooled_spread(cells).set_index("quantity").loc[LABEL_COLUMN]
    assert pooled["cells"] == 3 and pooled["df"] == 2 + 2 + 1
    assert math.isclose(pooled["pooled_sd"], math.sqrt((2 * 0.002 ** 2 + 2 * 0.002 ** 2 + 0.004 ** 2 / 2) / 5))


def test_the_cells_tables_and_macros_show_the_cells_in_display_units():
    table = _replicate_table().assign(contact_time_kinematic_s=0.028, contact_time_geometric_s=0.0277)
    cells = study_comparison.cell_statistics(table, ["dt", "rho"], "release")
    summary = {"factors": [{"label": "dt", "key": "simulation.drop_timestep_s"}, {"label": "rho", "key": "density_kg_m3"}]}
    rows = study_report.cells_table(cells, summary, "release").splitlines()
    assert len(rows) == 4 and rows[0].startswith("1e-06 & 10 & 3 & 12.00\\,$\\pm$\\,1.15 & 2.00 & 28.00 & ")
    assert rows[3].split(" & ")[3] == "70.00"  # a cell of one drop: no standard error
    m = report.Macros()
    study_report.cell_macros(m, cells, study_comparison.pooled_spread(cells), {LABEL_COLUMN: 0.0015}, "release")
    assert m.values["StudyReplicates"] == "1 to 3" and m.flags["StudyHasReplicates"] and m.values["StudyPooledDf"] == "5"
    assert m.values["StudyChaosFloorMm"] == "1.500"
    differences = study_comparison.cell_differences(cells, ["dt", "rho"], {"dt": 1e-6}, {})
    lines = study_report.cell_differences_table(differences, summary, "release", 0.05, (0.6, 0.8), (0.8, 1.0)).splitlines()
    assert lines[0].startswith("dt 2e-06 vs 1e-06 & rho 10 & $d_{\\mathrm{pen}}$ (mm) & 15.000 & 12.000 & 1.8 & 1.00")
    assert lines.count("\\midrule") == 1  # one rule between the two cells' quantities


def test_the_impact_macros_say_whether_the_law_lies_inside_the_intervals():
    fit = {"n": 30, "reached_floor": 2, "above_surface": 0, "density_ratio_min": 0.33, "density_ratio_max": 1.5, "floor_clearance_limit_m": 0.004, "confidence": 0.95, "r2": 0.9,
           "prefactor_m": 0.05, "density_ratio_exponent": 0.9, "density_ratio_low": 0.8, "density_ratio_high": 1.0,
           "drop_distance_exponent": 0.3, "drop_distance_low": 0.25, "drop_distance_high": 0.4,
           "law_density_ratio_exponent": 0.5, "law_drop_distance_exponent": 1 / 3, "law_stop_ratio": 3.0}
    exponents = pd.DataFrame({"group": "gap_m", "level": [0.001, 0.01], "exponent_of": "density_ratio", "n": 10,
                              "exponent": [1.2, 0.8], "low": [1.0, 0.6], "high": [1.4, 1.0], "law": 0.5})
    stopping = pd.DataFrame({"gap_m": [0.001, 0.01], "n": 10, "stop_ratio_mean": [2.5, 3.5], "stop_ratio_se": 0.1,
                             "stop_time_mean_s": 0.1, "impact_speed_mean_m_s": [0.14, 0.44]})
    kd = pd.DataFrame({"gap_m": [0.001, 0.01], "n": 10, "ell_m_s2": [8.0, 12.0], "low": [6.0, 11.0],
                       "high": [10.0, 14.0], "trajectory_rmse_m": 1e-4})
    m = study_report.impact_macros(fit, exponents, stopping, kd, {"ell_m_s2": 8.9, "n_train": 80})
    assert not m.flags["ImpactDensityLawInside"] and m.flags["ImpactDistanceLawInside"]
    assert m.flags["ImpactDensityExponentFalls"] and not m.flags["ImpactEllCommon"]
    assert m.flags["ImpactStopRatioRises"] and m.values["ImpactDensityRatioMax"] == "1.50"
    assert m.values["ImpactDensityExponentMin"] == "0.80" and m.values["ImpactStopRatioMax"] == "3.5"
    rendered = report.parse_macros(m.render())
    assert rendered["ImpactReachedFloor"] == "2" and rendered["ImpactCampaignEll"] == "8.9"
    assert rendered["ImpactCampaignEllDrops"] == "80"
    kd.loc[1, "low"] = 9.0
    assert study_report.impact_macros(fit, exponents, stopping, kd, None).flags["ImpactEllCommon"]


MODELS = {"test_fraction": 0.25, "split_seed": 12345, "cv_folds": 3, "random_state": 1, "n_jobs": 1,
          "ridge_alpha": [1e-3, 1.0], "random_forest": {"n_estimators": [20], "max_depth": [3], "min_samples_leaf": [1]}}


def test_model_scores_split_by_the_papers_protocol_and_by_level():
    rng = np.random.default_rng(0)
    n = 16
    table = pd.DataFrame({"drop_id": range(n), "density_kg_m3": rng.uniform(10, 45, n),
                          "level_gap": [0.001] * 8 + [0.01] * 8, **{c: rng.normal(size=n) for c in FEATURE_COLUMNS}})
    table[LABEL_COLUMN] = 0.01 + 0.002 * table["y_m"] - 0.001 * table["vy_m_s"]  # linear: Ridge is exact
    scores = study_comparison.model_scores(table, ["gap"], MODELS, "release")
    paper = scores[scores["protocol"] == "paper_split"]
    assert sorted(paper["model"]) == ["random_forest", "ridge"] and set(paper["n_test"]) == {4}
    assert paper.set_index("model").loc["ridge", "test_r2"] > 0.999
    by_level = scores[scores["protocol"] != "paper_split"]
    assert len(by_level) == 2 * 2 * 2  # levels x protocols x models
    held_out = by_level[(by_level["protocol"] == "leave_level_out") & (by_level["level"] == 0.01)]
    assert set(held_out["n_train"]) == {8} and set(held_out["n_test"]) == {8}
    # Too few drops for two folds of two and two test drops: no rows rather than a broken score.
    assert study_comparison.model_scores(table.head(5), ["gap"], MODELS, "release").empty


def test_paired_differences_give_the_mean_shift_of_twins_with_a_bootstrap_interval():
    n = 12
    shift = {LABEL_COLUMN: -0.002, **{c: 0.0 for c in FEATURE_COLUMNS}}
    rows, features = [], []
    rng = np.random.default_rng(3)
    for i in range(n):
        noise = rng.normal(0, 1e-4)
        for j, (kind, twin_key) in enumerate((("drop", f"twin_{i}"), ("twin", ""))):
            drop_id = 2 * i + j
            rows.append({"drop_id": drop_id, "density_kg_m3": 20.0, "included": True,
                         "study_key": f"{kind}_{i}", "twin_key": twin_key, "twin_only": kind == "twin",
                         LABEL_COLUMN: 0.03 + (shift[LABEL_COLUMN] + noise if kind == "drop" else 0.0)})
            features.append({"drop_id": drop_id, "window_origin": "release", "window_s": 0.05,
                             **{c: float(i) for c in FEATURE_COLUMNS}})
    twins = study_comparison.paired_differences(pd.DataFrame(rows), pd.DataFrame(features), 0.05, "release",
                                                {LABEL_COLUMN: 0.001}, resamples=500, seed=1, confidence=0.95)
    label = twins.set_index("quantity").loc[LABEL_COLUMN]
    assert label["n"] == n and abs(label["mean"] + 0.002) < 1e-4 and label["low"] < label["mean"] < label["high"]
    assert label["high"] < 0 and math.isclose(label["chaos_sd"], math.sqrt(2) * 0.001)
    assert math.isclose(label["z_chaos"], label["mean"] / (math.sqrt(2) * 0.001 / math.sqrt(n)))
    assert twins.set_index("quantity").loc["y_m", "mean"] == 0
    # A pair whose twin is not included is no pair; with none left, no rows.
    excluded = pd.DataFrame(rows).assign(included=lambda t: ~t["twin_only"])
    assert study_comparison.paired_differences(excluded, pd.DataFrame(features), 0.05, "release", {}, 10, 1, 0.95).empty
    no_twins = pd.DataFrame(rows).assign(twin_key="")
    assert study_comparison.paired_differences(no_twins, pd.DataFrame(features), 0.05, "release", {}, 10, 1, 0.95).empty


def test_the_campaign_report_calls_one_section_per_study_and_none_without():
    assert "ReportStudies" not in study_report.study_sections([], "../studies")
    lines = study_report.study_sections([("height_density", "impact_scaling"), ("cross_engine", "engine_comparison")],
                                        "../studies").splitlines()
    assert lines[1:] == ["\\ReportStudies", "\\ReportStudySection{height_density}{../studies/height_density/report/"
                         "generated}{../studies/height_density/figures/scaling.pdf}",
                         "\\ReportEngineSection{cross_engine}{../studies/cross_engine/report/"
                         "generated}{../studies/cross_engine/figures/engines.pdf}"]
