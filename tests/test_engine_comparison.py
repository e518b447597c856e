"""The engine comparison on drops made by hand: the differences, spreads and costs are known by
construction, so every number the analysis gives is checked against its own arithmetic."""
import math

import numpy as np
import pandas as pd
import pytest

from penetration.learning import engine_comparison as ec
from penetration.vocabulary import FEATURE_COLUMNS, LABEL_COLUMN

pytestmark = pytest.mark.unit

WINDOW_S = 0.05
PAIRED = [12.0, 18.0, 24.0, 30.0, 36.0, 42.0]
REPLICATED = [15.0, 40.0]
CELLS = [("liggghts", "liggghts"), ("lammps", "liggghts"), ("liggghts", "lammps"), ("lammps", "lammps")]
# LAMMPS on the imported bed sinks 1 mm deeper; LIGGGHTS on LAMMPS's bed 2 mm shallower, LAMMPS 3.
LABEL_SHIFT_M = {CELLS[0]: 0.0, CELLS[1]: 1e-3, CELLS[2]: -2e-3, CELLS[3]: -3e-3}
# Replicates: the label at +-spread around the ensemble's mean (sd of [-s, 0, +s] is s).
SPREAD_M = {CELLS[0]: 0.4e-3, CELLS[1]: 0.3e-3, CELLS[2]: 0.6e-3, CELLS[3]: 0.5e-3}
CPU_PER_STEP_S = {CELLS[0]: 0.33e-3, CELLS[1]: 0.38e-3, CELLS[2]: 0.34e-3, CELLS[3]: 0.36e-3}
BED_FOLDERS = {CELLS[0]: "bed", CELLS[1]: "bed/lammps", CELLS[2]: "store/beds/abc/liggghts", CELLS[3]: "store/beds/abc"}


def _label(rho: float) -> float:
    return 1.4e-3 * rho  # a depth that grows with the density, as the campaign's does


def study_frames():
    drops, features, stops = [], [], {}
    for engine, settled_by in CELLS:
        cell = (engine, settled_by)
        shots = [(rho, 0.0, 0.0) for rho in PAIRED]
        shots += [(rho, dx, s) for rho in REPLICATED for dx, s in ((-1e-6, -1), (0.0, 0), (1e-6, 1))]
        for rho, dx, sign in shots:
            drop_id = len(drops)
            label = _label(rho) + LABEL_SHIFT_M[cell] + sign * SPREAD_M[cell]
            key = f"engine_{engine}__bed_{settled_by}__rho_{rho:.3f}__dx_{dx * 1e6:g}um"
            drops.append({"drop_id": drop_id, "study_key": key, "density_key": f"{rho:.3f}", "density_kg_m3": rho,
                          "release_x_offset_m": dx, "bed_folder": BED_FOLDERS[cell],
                          "included": True, "twin_only": False, LABEL_COLUMN: label,
                          "contact_time_geometric_s": 0.0277, "contact_time_kinematic_s": 0.028,
                          "level_engine": engine, "level_bed": settled_by, "level_rho": rho})
            # Features: the label's linear image (a model can learn it), plus the cell's shift.
            features.append({"drop_id": drop_id, "window_origin": "release", "window_s": WINDOW_S,
                             **{c: label * (k + 1) + 1e-4 * k * rho for k, c in enumerate(FEATURE_COLUMNS)}})
            steps = 100_000 + 2000 * int(rho)
            stops[drop_id] = {"cpu_time_s": steps * CPU_PER_STEP_S[cell], "steps": steps}
    return pd.DataFrame(drops), pd.DataFrame(features), stops


@pytest.fixture(scope="module")
def table():
    drops, features, _ = study_frames()
    return ec.engine_table(drops, features, WINDOW_S, "release", "engine", "bed")


def test_paired_drops_are_the_unshifted_drops_at_densities_without_replicates(table):
    paired = table[table["paired"]]
    assert sorted(set(paired["density_kg_m3"])) == PAIRED
    assert len(paired) == len(PAIRED) * len(CELLS)
    assert set(table.loc[table["replicate"], "density_kg_m3"]) == set(REPLICATED)
    assert ec.cells_of(table) == CELLS
    assert ec.cell_beds(table) == {ec.cell_name(*cell): BED_FOLDERS[cell] for cell in CELLS}
    # Each cell against the reference, and on LAMMPS's bed the engine alone.
    assert ec.contrasts(table) == [(cell, CELLS[0]) for cell in CELLS[1:]] + [(CELLS[3], CELLS[2])]


def test_the_label_shift_and_the_chaos_sd_are_those_built_in(table):
    differences = ec.paired_differences(table, [LABEL_COLUMN])
    assert len(differences) == len(ec.contrasts(table))
    for row in differences.itertuples():
        cell, against = (row.engine, row.settled_by), (row.against_engine, row.against_settled_by)
        assert row.n_pairs == len(PAIRED)
        assert row.mean_difference == pytest.approx(LABEL_SHIFT_M[cell] - LABEL_SHIFT_M[against], abs=1e-12)
        assert row.sd_difference == pytest.approx(0.0, abs=1e-12)  # the same shift at every density
        assert row.chaos_sd_difference == pytest.approx(math.hypot(SPREAD_M[against], SPREAD_M[cell]), rel=1e-9)
        assert row.chaos_df == 2 * len(REPLICATED)  # 3 replicates per density: 2 degrees of freedom each
    sd, df = ec.chaos_sd(table, CELLS[3], LABEL_COLUMN)
    assert (sd, df) == (pytest.approx(SPREAD_M[CELLS[3]], rel=1e-9), 4)


def test_a_scattered_difference_gives_its_paired_z():
    drops, features, _ = study_frames()
    scatter = np.array([1, -1, 2, -2, 3, 1]) * 1e-4  # added to the LAMMPS drops at the paired densities
    lammps = (drops["level_engine"] == "lammps") & (drops["level_bed"] == "liggghts") & (drops["release_x_offset_m"] == 0)
    paired = lammps & drops["density_kg_m3"].isin(PAIRED)
    drops.loc[paired, LABEL_COLUMN] += scatter[np.searchsorted(PAIRED, drops.loc[paired, "density_kg_m3"])]
    table = ec.engine_table(drops, features, WINDOW_S, "release", "engine", "bed")
    row = ec.paired_differences(table, [LABEL_COLUMN]).iloc[0]
    difference = LABEL_SHIFT_M[CELLS[1]] + scatter
    assert row["mean_difference"] == pytest.approx(difference.mean(), abs=1e-12)
    assert row["sd_difference"] == pytest.approx(difference.std(ddof=1), rel=1e-9)
    assert row["z"] == pytest.approx(difference.mean() / (difference.std(ddof=1) / math.sqrt(6)), rel=1e-9)


def test_costs_per_drop_and_per_step_against_the_reference(table):
    _, _, stops = study_frames()
    costs = ec.engine_costs(table, stops).set_index(["engine", "settled_by"])
    steps = np.array([100_000 + 2000 * int(rho) for rho in PAIRED])
    for cell in CELLS:
        assert costs.loc[cell, "n"] == len(PAIRED)
        assert costs.loc[cell, "cpu_per_step_ms"] == pytest.approx(1e3 * CPU_PER_STEP_S[cell], rel=1e-9)
        assert costs.loc[cell, "cpu_s_mean"] == pytest.approx(steps.mean() * CPU_PER_STEP_S[cell], rel=1e-9)
        assert costs.loc[cell, "cpu_per_step_ratio"] == pytest.approx(CPU_PER_STEP_S[cell] / CPU_PER_STEP_S[CELLS[0]])


def test_models_trained_on_one_engine_are_scored_on_every_cell(table):
    campaign_densities = np.linspace(10, 45, 40)
    labels = _label(campaign_densities)
    campaign = pd.DataFrame({"drop_id": range(40), "density_key": [f"{r:.3f}" for r in campaign_densities],
                             "density_kg_m3": campaign_densities, LABEL_COLUMN: labels,
                             **{c: labels * (k + 1) + 1e-4 * k * campaign_densities for k, c in enumerate(FEATURE_COLUMNS)}})
    hyper = {"ridge": {"alpha": 1e-6}, "random_forest": {"n_estimators": 20, "max_depth": None}}
    predictions = ec.transfer_predictions(table, campaign, hyper, splits=3, seed=1, random_state=0)
    scores = ec.transfer_scores(predictions)
    # 4 training sets of cells plus the campaign, each tested on 4 cells, for 2 models.
    assert len(scores) == 2 * 5 * 4
    assert set(scores["n"]) == {len(PAIRED)}
    diagonal = scores[scores["train_set"] == scores["test_engine"] + "_on_" + scores["test_settled_by"]]
    assert diagonal["out_of_fold"].all() and len(diagonal) == 2 * 4
    # Ridge learns the linear map exactly: the campaign's model predicts every cell's label.
    ridge = scores[(scores["model"] == "ridge") & (scores["train_set"] == ec.CAMPAIGN_SET)]
    assert (ridge["r2"] > 0.999).all()
    # The campaign's drops at the paired densities are not in its training set.
    assert set(scores.loc[scores["train_set"] == ec.CAMPAIGN_SET, "n_train"]) == {40}
    bootstrap = ec.transfer_bootstrap(predictions, resamples=50, seed=2, confidence=0.9)
    assert len(bootstrap) == 2 * 3 * 2  # models x non-reference cells x (r2, mae)
    assert (bootstrap["low"] <= bootstrap["difference"] + 1e-12).all()


def test_a_study_without_the_reference_cell_is_refused():
    drops, features, _ = study_frames()
    keep = drops["level_engine"] == "lammps"
    table = ec.engine_table(drops[keep], features[features["drop_id"].isin(drops.loc[keep, "drop_id"])],
                            WINDOW_S, "release", "engine", "bed")
    with pytest.raises(ValueError, match="no drops of the reference cell"):
        ec.cells_of(table)
