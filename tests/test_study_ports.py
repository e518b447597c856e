"""The special cases ported to study files reproduce the tables their hand-run tools and
special rules shipped: the extrapolation drops, the independent beds, the time-step
convergence ensembles, the noise-floor replicates and the calibration. Each study's tree is
shipped in results/studies/<name>/; the drops are the same drops (read from the campaign,
adopted, or rerun bit for bit), so the numbers agree to the digits the old tables kept."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from penetration.learning.study_comparison import QUANTITIES, TWIN_CAMPAIGNS
from penetration.vocabulary import LABEL_COLUMN

REPO = Path(__file__).resolve().parents[1]
RESULTS = REPO / "results"

pytestmark = pytest.mark.unit


def study_csv(name: str, path: str) -> pd.DataFrame:
    return pd.read_csv(RESULTS / "studies" / name / path)


def test_the_extrapolation_study_reproduces_the_shipped_extrapolation_dataset():
    # The ported special case: the same three drops, read from the campaign, give the same rows.
    shipped = REPO / "results" / "beyond" / "extrapolation" / "dataset"
    tree = REPO / "results" / "studies" / "extrapolation" / "dataset"
    old = pd.read_csv(shipped / "drops.csv", dtype=str).drop(columns="drop_id")
    new = pd.read_csv(tree / "drops.csv", dtype=str)
    assert list(new["drop_folder"]) == [f"drops/rho_{key}" for key in old["density_key"]]
    pd.testing.assert_frame_equal(new[old.columns], old)
    old_features = pd.read_csv(shipped / "features.csv", dtype=str).drop(columns="drop_id")
    new_features = pd.read_csv(tree / "features.csv", dtype=str)
    release = new_features[new_features["window_origin"] == "release"].reset_index(drop=True)
    pd.testing.assert_frame_equal(release[old_features.columns], old_features)


def test_the_independent_beds_study_reproduces_the_shipped_independent_bed_dataset():
    # The ported special case: the campaign's 30 drops on beds of their own, adopted into the
    # store (operations/adoption.py), give the rows that campaign's dataset holds.
    shipped = pd.read_csv(REPO / "results" / "independent_beds" / "dataset" / "drops.csv", dtype=str)
    study = pd.read_csv(REPO / "results" / "studies" / "independent_beds" / "dataset" / "drops.csv", dtype=str)
    twins = study[study["twin_only"] == "True"]
    study = study[study["twin_only"] == "False"].reset_index(drop=True)
    assert len(study) == 30 and study["bed_folder"].nunique() == 30
    # Their twins: the same densities on the campaign's bed, the per-contact campaign's drops.
    assert sorted(twins["density_key"]) == sorted(study["density_key"]) and set(twins["bed_folder"]) == {"bed"}
    assert set(twins["drop_folder"].str.slice(0, 12)) == {"store/drops/"}
    columns = [c for c in shipped.columns if c not in ("drop_id", "bed_id")]
    pd.testing.assert_frame_equal(study[columns], shipped[columns])
    assert set(study["drop_folder"].str.slice(0, 12)) == {"store/drops/"}


# The shared-bed comparison as the beyond rule shipped it while the campaign ran per contact
# (commit c0df96d): the study's twins are those per-contact drops (its base pins the path).
PER_CONTACT_COMPARISON = REPO / "tests" / "references" / "independent_beds_per_contact"


def test_the_independent_beds_twins_reproduce_the_shipped_shared_bed_comparison():
    # Drop minus twin is the independent-bed drop minus its shared-bed drop (bed_comparison.py).
    shipped = json.loads((PER_CONTACT_COMPARISON / "summary.json").read_text())
    twins = pd.read_csv(REPO / "results" / "studies" / "independent_beds" / "comparison" / "twins.csv")
    label = twins[(twins["window_origin"] == "release") & (twins["quantity"] == "penetration_depth_m")].iloc[0]
    assert label["n"] == shipped["n_pairs"] == 30
    assert math.isclose(label["mean"], shipped["difference_mean_m"], rel_tol=1e-12)
    assert math.isclose(label["sd"], shipped["difference_sd_m"], rel_tol=1e-12)
    assert math.isclose(label["se"], shipped["difference_mean_se_m"], rel_tol=1e-12)


def test_the_independent_beds_twin_scores_reproduce_the_shipped_model_comparison():
    # The same repeated K-fold folds over the same 30 pairs, the campaign's hyperparameters: the
    # models the fast campaign tuned alike (Ridge's alpha; the forest's depth moved from 5 to 8).
    renamed = {new: old for old, new in TWIN_CAMPAIGNS.items()}
    then = json.loads((PER_CONTACT_COMPARISON / "summary.json").read_text())["hyperparameters"]
    now = json.loads((RESULTS / "models" / "window_050ms" / "metrics.json").read_text())["models"]
    alike = [model for model, params in then.items() if now[model]["best_params"] == params]
    assert "ridge" in alike
    for name in ("scores", "bootstrap"):
        shipped = pd.read_csv(PER_CONTACT_COMPARISON / f"{name}.csv")
        shipped = shipped[shipped["model"].isin(alike)]
        study = study_csv("independent_beds", f"comparison/twin_{name}.csv")
        study = study[(study["window_origin"] == "release") & study["model"].isin(alike)].assign(
            campaign=lambda t: t["campaign"].map(renamed))
        merged = shipped.merge(study, on=["campaign", "model", "metric"], suffixes=("_shipped", ""), validate="one_to_one")
        assert len(merged) == len(shipped) > 0
        for column in ("mean", "low", "high") if name == "scores" else ("estimate", "difference", "low", "high"):
            np.testing.assert_allclose(merged[column], merged[f"{column}_shipped"], rtol=1e-12, atol=0, err_msg=column)


def test_the_timestep_study_reproduces_the_shipped_ensemble_statistics_and_comparison():
    # The tables of the hand-run tool the study replaced, written with 8 significant digits.
    shipped = pd.read_csv(RESULTS / "ensembles" / "timestep" / "statistics.csv")
    shipped["dt"] = shipped["setting"].str.removeprefix("timestep_s-").astype(float)
    cells = study_csv("timestep_convergence", "comparison/cells.csv")
    cells = cells[(cells["window_origin"] == "release") & cells["quantity"].isin(QUANTITIES)]
    merged = shipped.merge(cells, left_on=["dt", "density_kg_m3", "quantity"],
                           right_on=["level_dt", "level_rho", "quantity"], suffixes=("_shipped", ""), validate="one_to_one")
    assert len(merged) == len(shipped) == 2 * 3 * len(QUANTITIES)
    assert (merged["n"] == merged["n_shipped"]).all()
    np.testing.assert_allclose(merged["mean"], merged["mean_shipped"], rtol=1e-7, atol=0)
    # The sd of y(50 ms), ~1e-5 m on ~0.1 m, cancels 4 digits: the tool and the study, whose y
    # at the window's end differ by ~1e-11 m, agree there to 1e-6 (the others to 1e-7).
    for column in ("sd", "se"):
        np.testing.assert_allclose(merged[column], merged[f"{column}_shipped"], rtol=2e-6, atol=0)
    comparison = pd.read_csv(RESULTS / "ensembles" / "timestep" / "comparison.csv")
    differences = study_csv("timestep_convergence", "comparison/cell_differences.csv")
    differences = differences[differences["window_origin"] == "release"]
    merged = comparison.merge(differences, left_on=["density_kg_m3", "quantity"], right_on=["level_rho", "quantity"],
                              suffixes=("_shipped", ""), validate="one_to_one")
    assert len(merged) == len(comparison) == 3 * len(QUANTITIES)
    assert set(differences["factor"]) == {"dt"} and set(differences["reference_level"]) == {1e-6}
    # z of y(50 ms) at 45 kg/m^3 rests on a mean difference of 1e-7 m, where the two paths'
    # ~1e-11 m differences in y show: z to 1e-4 absolute (the report prints one decimal).
    np.testing.assert_allclose(merged["z"], merged["z_shipped"], rtol=1e-6, atol=1e-4)
    np.testing.assert_allclose(merged["sd_ratio"], merged["sd_ratio_shipped"], rtol=2e-6)
    assert (merged["means_agree"] == merged["means_agree_shipped"]).all()
    assert (merged["spreads_alike"] == merged["spreads_alike_shipped"]).all()


def test_the_noise_floor_study_reproduces_the_shipped_chaos_floor():
    # Its drops are the timestep study's 1 us drops: the same folders, read by both studies.
    floor = json.loads((RESULTS / "beyond" / "noise_floor" / "noise_floor.json").read_text())
    pooled = study_csv("noise_floor", "comparison/pooled_spread.csv")
    pooled = pooled[pooled["window_origin"] == "release"].set_index("quantity")
    assert pooled.loc[LABEL_COLUMN, "df"] == floor["pooled_df"] and pooled.loc[LABEL_COLUMN, "drops"] == floor["n_members"]
    assert math.isclose(pooled.loc[LABEL_COLUMN, "pooled_sd"], floor["pooled_label_sd_m"], rel_tol=1e-7)
    # The shipped floor was computed from members.csv, whose 8 digits round y(50 ms) to 1e-9 m:
    # that moves the ~2e-5 m sd of y by ~1e-5 of itself (the other features far less).
    for column, values in floor["features"].items():
        assert math.isclose(pooled.loc[column, "pooled_sd"], values["pooled_within_sd"], rel_tol=1e-4), column
    cells = study_csv("noise_floor", "comparison/cells.csv")
    label = cells[(cells["window_origin"] == "release") & (cells["quantity"] == LABEL_COLUMN)].set_index("level_rho")
    for density, mean in floor["label_mean_m"].items():
        assert math.isclose(label.loc[float(density), "mean"], mean, rel_tol=1e-8)
    noise = set(pd.read_csv(RESULTS / "studies" / "noise_floor" / "dataset" / "drops.csv")["drop_folder"])
    timestep = pd.read_csv(RESULTS / "studies" / "timestep_convergence" / "dataset" / "drops.csv")
    assert noise == set(timestep.loc[timestep["level_dt"] == 1e-6, "drop_folder"]) and len(noise) == 20


def test_the_calibration_study_reproduces_the_shipped_calibration_table():
    # The table of the hand-run tool the study replaced, written with 6 significant digits; one bed per
    # material setting, the campaign's own for the campaign's setting.
    shipped = pd.read_csv(RESULTS / "calibration" / "calibration.csv")
    drops = study_csv("calibration", "dataset/drops.csv")
    keys = ["level_mu", "level_young", "level_e", "level_dt", "level_rho"]
    shipped_keys = ["material.friction", "material.youngs_modulus_Pa", "material.restitution", "drop_timestep_s",
                    "density_kg_m3"]
    merged = shipped.merge(drops, left_on=shipped_keys, right_on=keys, suffixes=("_shipped", ""), validate="one_to_one")
    assert len(merged) == len(shipped) == 15
    for column in ("penetration_depth_m", "time_of_max_penetration_s", "contact_time_geometric_s",
                   "contact_time_kinematic_s"):
        np.testing.assert_allclose(merged[column], merged[f"{column}_shipped"], rtol=1e-5, atol=0, err_msg=column)
    np.testing.assert_allclose(merged["bed_y_sup_m"], merged["y_sup_m"], rtol=1e-5)
    assert (merged["stop_reason"] == merged["stop_reason_shipped"]).all()
    assert (merged["blocks_run"] == merged["blocks_run_shipped"]).all()
    for row in merged.itertuples():
        bed = json.loads((RESULTS / row.bed_folder / "bed.json").read_text())
        assert math.isclose(bed["packing_fraction"], row.packing_fraction, rel_tol=1e-5)
        assert bed["grain_count"] == row.grain_count
    assert merged.loc[merged["setting"] == "friction-0.3", "bed_folder"].eq("bed").all()
    assert drops["bed_folder"].nunique() == 5
