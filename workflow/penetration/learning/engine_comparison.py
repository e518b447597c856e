"""The same drops in two DEM engines: the analysis engine_comparison of a study with the factor
simulation.engine (studies/cross_engine.yaml).

A drop's engine cell is the engine that ran it and the engine that settled its bed
(bed.settled_by); the reference cell is LIGGGHTS on LIGGGHTS's bed, the drops as the campaign
runs them. The study's drops split in two sets:

- the paired drops: unshifted drops at the densities where no cell has replicates; a drop of
  one cell and the drop of the reference cell at the same density are the same drop, to the
  engine (and the bed).
- the replicates: drops at the replicate densities, whose spread within a cell (pooled over
  those densities) is that cell's chaos sd.

On them:

- `contrasts`: which cells are compared: every cell with the reference, and on a bed another
  engine settled, LAMMPS with LIGGGHTS on that bed (the engine alone, on the other bed).
- `paired_differences`: per contrast and quantity (the label, the six features of one window,
  the contact times), cell minus the cell it is compared with over the pairs: the mean, its
  paired z (mean over its standard error), the sd, and the sd against the chaos sd of a
  difference (the two cells' chaos sds in quadrature). |z| < 2 is a shift these pairs do not
  resolve; an sd ratio near 1 says the engine changes a drop no more than the chaos does.
- `transfer_scores`: the paper's models with the campaign's tuned hyperparameters, trained on
  one set and tested on each cell's paired drops: the campaign's own drops at the other
  densities (the paper's models, which never saw these densities), and each cell's paired drops
  (out of fold when a cell is tested on itself: K-fold over its drops). For the campaign's
  models, `transfer_bootstrap` gives a paired bootstrap interval (over the densities) of each
  cell's score minus the reference cell's.
- `engine_costs`: CPU seconds per paired drop and per step in each cell, from the drops' stop
  records; the same densities in every cell, run in one session.

SI units throughout (metres, seconds, kg/m^3).
"""
from __future__ import annotations

import math
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from penetration.learning import evaluation
from penetration.learning.study_comparison import CELL_QUANTITIES, study_table
from penetration.vocabulary import FEATURE_COLUMNS, LABEL_COLUMN, LEVEL_PREFIX, MODEL_KEYS

REFERENCE = ("liggghts", "liggghts")  # (engine, bed settled by): the campaign's drops
CELL_COLUMNS = ["engine", "settled_by"]
# Below this fraction of the quantity's mean a spread is round-off, not a spread.
RELATIVE_ZERO = 1e-9
# The training set of the paper's models as the campaign fitted them: its own drops.
CAMPAIGN_SET = "campaign"
PAIR_COLUMNS = ["engine", "settled_by", "against_engine", "against_settled_by", "quantity", "n_pairs", "mean_reference", "mean_difference", "se", "z",
                "sd_difference", "chaos_sd_difference", "sd_ratio", "chaos_df"]
TRANSFER_COLUMNS = ["model", "train_set", "test_engine", "test_settled_by", "n_train", "n", "r2", "mae_m",
                    "rmse_m", "bias_m", "out_of_fold"]
TRANSFER_BOOTSTRAP_COLUMNS = ["model", "test_engine", "test_settled_by", "metric", "difference", "low", "high",
                              "confidence", "n_resamples"]
COST_COLUMNS = ["engine", "settled_by", "n", "cpu_s_mean", "cpu_s_sd", "cpu_s_min", "cpu_s_max", "steps_mean",
                "cpu_per_step_ms", "cpu_per_drop_ratio", "cpu_per_step_ratio"]


def cell_name(engine: str, settled_by: str) -> str:
    """A cell as a set name ("lammps_on_liggghts"): the engine, then the bed's engine."""
    return f"{engine}_on_{settled_by}"


def engine_table(drops: pd.DataFrame, features: pd.DataFrame, window_s: float, origin: str,
                 engine_label: str, settled_by_label: str | None) -> pd.DataFrame:
    """study_table (included drops with the label, features, contact times, levels) with the
    drop's engine, its bed's engine (liggghts without a bed.settled_by factor), its density
    key and release shift, and whether it is a paired drop or a replicate."""
    table = study_table(drops, features, window_s, origin)
    extra = drops[["drop_id", "density_key", "release_x_offset_m", "bed_folder"]]
    table = table.merge(extra, on="drop_id", validate="one_to_one")
    table["engine"] = table[f"{LEVEL_PREFIX}{engine_label}"].astype(str)
    table["settled_by"] = (table[f"{LEVEL_PREFIX}{settled_by_label}"].astype(str) if settled_by_label
                           else REFERENCE[1])
    counts = table.groupby(["engine", "settled_by", "density_key"])["drop_id"].transform("size")
    replicated = set(table.loc[counts > 1, "density_key"])
    table["paired"] = ~table["density_key"].isin(replicated) & (table["release_x_offset_m"] == 0)
    table["replicate"] = table["density_key"].isin(replicated)
    return table


def cells_of(table: pd.DataFrame) -> list[tuple[str, str]]:
    """The engine cells: the reference first, then the other engines on the reference's bed
    (the engine alone differs), then each other bed, the reference's engine on it first."""
    cells = set(zip(table["engine"], table["settled_by"]))
    if REFERENCE not in cells:
        raise ValueError(f"no drops of the reference cell (engine {REFERENCE[0]} on a bed settled by {REFERENCE[1]})")
    return [REFERENCE, *sorted(cells - {REFERENCE}, key=lambda c: (c[1] != REFERENCE[1], c[1], c[0] != REFERENCE[0], c[0]))]


def cell_beds(table: pd.DataFrame) -> dict[str, str]:
    """Cell name -> the folder (under results_dir) of the bed its drops read; ValueError for a
    cell whose drops fall on more than one bed (a study that also varies the bed's settings)."""
    beds = {}
    for cell in cells_of(table):
        folders = sorted(set(_cell(table, cell)["bed_folder"]))
        if len(folders) != 1:
            raise ValueError(f"the drops of {cell_name(*cell)} fall on {len(folders)} beds ({', '.join(folders)}); "
                             f"an engine cell is one bed")
        beds[cell_name(*cell)] = folders[0]
    return beds


def _cell(table: pd.DataFrame, cell: tuple[str, str]) -> pd.DataFrame:
    return table[(table["engine"] == cell[0]) & (table["settled_by"] == cell[1])]


def chaos_sd(table: pd.DataFrame, cell: tuple[str, str], quantity: str) -> tuple[float, int]:
    """The cell's within-density sd of one quantity over its replicates, pooled over its
    replicate densities, and its degrees of freedom (NaN, 0 without replicates)."""
    part = _cell(table, cell)
    part = part[part["replicate"]]
    groups = part.groupby("density_key")[quantity]
    df = int((groups.size() - 1).clip(lower=0).sum())
    if df == 0:
        return math.nan, 0
    return math.sqrt(float(groups.apply(lambda v: ((v - v.mean()) ** 2).sum()).sum()) / df), df


def contrasts(table: pd.DataFrame) -> list[tuple[tuple[str, str], tuple[str, str]]]:
    """(cell, the cell it is compared with): every cell with the reference, then each cell on a
    bed the reference's engine did not settle with the reference's engine's cell on that bed."""
    cells = cells_of(table)
    pairs_ = [(cell, REFERENCE) for cell in cells[1:]]
    for cell in cells[1:]:
        same_bed = (REFERENCE[0], cell[1])
        if cell[1] != REFERENCE[1] and cell != same_bed and same_bed in cells:
            pairs_.append((cell, same_bed))
    return pairs_


def pairs(table: pd.DataFrame, cell: tuple[str, str], quantity: str = LABEL_COLUMN,
          against: tuple[str, str] = REFERENCE) -> pd.DataFrame:
    """The cell's paired drops beside those of `against` at the same densities: density_key,
    reference (against's value), value (of `quantity`), sorted by density."""
    paired = table[table["paired"]]
    reference = _cell(paired, against)[["density_key", "density_kg_m3", quantity]]
    other = _cell(paired, cell)[["density_key", quantity]]
    merged = reference.merge(other, on="density_key", suffixes=("_reference", ""), validate="one_to_one")
    merged = merged.rename(columns={f"{quantity}_reference": "reference", quantity: "value"})
    return merged.sort_values("density_kg_m3").reset_index(drop=True)


def paired_differences(table: pd.DataFrame, quantities: Sequence[str] = CELL_QUANTITIES) -> pd.DataFrame:
    """Rows of PAIR_COLUMNS: each contrast, each quantity."""
    rows = []
    for cell, against in contrasts(table):
        for quantity in quantities:
            matched = pairs(table, cell, quantity, against)
            difference = (matched["value"] - matched["reference"]).to_numpy()
            n = len(difference)
            sd = float(np.std(difference, ddof=1)) if n > 1 else math.nan
            se = sd / math.sqrt(n) if n > 1 else math.nan
            mean = float(difference.mean()) if n else math.nan
            chaos_against, df_against = chaos_sd(table, against, quantity)
            chaos_cell, df_cell = chaos_sd(table, cell, quantity)
            chaos = math.hypot(chaos_against, chaos_cell)
            # A difference the same for every pair (a contact time, which the bed alone sets) has
            # no z, and a quantity the chaos does not move has no sd ratio: both would be x/0.
            tiny = RELATIVE_ZERO * abs(float(matched["reference"].mean())) if n else 0.0
            se = se if se > tiny else math.nan
            chaos = chaos if chaos > tiny else math.nan
            rows.append({"engine": cell[0], "settled_by": cell[1], "against_engine": against[0],
                         "against_settled_by": against[1], "quantity": quantity, "n_pairs": n,
                         "mean_reference": float(matched["reference"].mean()) if n else math.nan,
                         "mean_difference": mean, "se": se, "z": mean / se if se and se == se else math.nan,
                         "sd_difference": sd, "chaos_sd_difference": chaos,
                         "sd_ratio": sd / chaos if chaos and chaos == chaos else math.nan,
                         "chaos_df": min(df_against, df_cell)})
    return pd.DataFrame(rows, columns=PAIR_COLUMNS)


def _fit(model: str, train: pd.DataFrame, hyperparameters: Mapping[str, dict], random_state: int):
    pipeline = evaluation.fixed_pipeline(model, hyperparameters[model], random_state)
    return pipeline.fit(train[FEATURE_COLUMNS], train[LABEL_COLUMN].to_numpy())


def _out_of_fold(model: str, drops: pd.DataFrame, hyperparameters: Mapping[str, dict], splits: int, seed: int,
                 random_state: int) -> np.ndarray:
    """Predictions of each drop by a model fitted on the other folds (one K-fold repeat, at most
    one fold per drop); NaN for a cell of fewer than three drops (no fold trains on two)."""
    indexed = drops.set_index("drop_id")
    predicted = pd.Series(np.nan, index=indexed.index)
    splits = min(int(splits), len(indexed))
    if len(indexed) < 3:
        return predicted.to_numpy()
    for _, _, train_ids, test_ids in evaluation.kfold_splits(indexed.index, 1, splits, seed):
        fitted = _fit(model, indexed.loc[train_ids].reset_index(), hyperparameters, random_state)
        predicted.loc[test_ids] = fitted.predict(indexed.loc[test_ids, FEATURE_COLUMNS])
    return predicted.loc[drops["drop_id"]].to_numpy()


def transfer_predictions(table: pd.DataFrame, campaign: pd.DataFrame, hyperparameters: Mapping[str, dict],
                         splits: int, seed: int, random_state: int) -> pd.DataFrame:
    """One row per (model, training set, test drop): density_key, density, real and predicted
    label. campaign: the campaign's table (evaluation.campaign_table) with density_key; its
    drops at the paired densities are left out of its training set."""
    paired = table[table["paired"]]
    cells = cells_of(table)
    test_sets = {cell: _cell(paired, cell).sort_values("density_kg_m3") for cell in cells}
    training = {CAMPAIGN_SET: campaign[~campaign["density_key"].isin(set(paired["density_key"]))]}
    training.update({cell_name(*cell): test_sets[cell] for cell in cells})
    rows = []
    for model in MODEL_KEYS:
        for name, train in training.items():
            fitted = _fit(model, train, hyperparameters, random_state)
            for cell, test in test_sets.items():
                out_of_fold = name == cell_name(*cell)
                predicted = (_out_of_fold(model, test, hyperparameters, splits, seed, random_state) if out_of_fold
                             else fitted.predict(test[FEATURE_COLUMNS]))
                rows.append(pd.DataFrame({"model": model, "train_set": name, "test_engine": cell[0],
                                          "test_settled_by": cell[1], "n_train": len(train),
                                          "out_of_fold": out_of_fold, "density_key": test["density_key"].to_numpy(),
                                          "density_kg_m3": test["density_kg_m3"].to_numpy(),
                                          "real_m": test[LABEL_COLUMN].to_numpy(), "predicted_m": predicted}))
    return pd.concat(rows, ignore_index=True)


def transfer_scores(predictions: pd.DataFrame) -> pd.DataFrame:
    """Rows of TRANSFER_COLUMNS from transfer_predictions."""
    rows = []
    keys = ["model", "train_set", "test_engine", "test_settled_by", "n_train", "out_of_fold"]
    for values, part in predictions.groupby(keys, sort=False):
        score = evaluation.scores(part["real_m"], part["predicted_m"])
        rows.append({**dict(zip(keys, values)), **{k: score[k] for k in ("n", "r2", "mae_m", "rmse_m", "bias_m")}})
    return pd.DataFrame(rows, columns=TRANSFER_COLUMNS)


def transfer_bootstrap(predictions: pd.DataFrame, resamples: int, seed: int, confidence: float) -> pd.DataFrame:
    """The campaign-trained models: each cell's R^2 and MAE minus the reference cell's, with a
    percentile interval from resampling the paired densities (the same in both cells)."""
    rows = []
    campaign = predictions[predictions["train_set"] == CAMPAIGN_SET]
    rng = np.random.default_rng(seed)
    for model in MODEL_KEYS:
        part = campaign[campaign["model"] == model]
        reference = part[(part["test_engine"] == REFERENCE[0]) & (part["test_settled_by"] == REFERENCE[1])]
        for (engine, settled_by), cell in part.groupby(["test_engine", "test_settled_by"], sort=False):
            if (engine, settled_by) == REFERENCE:
                continue
            matched = reference.merge(cell, on="density_key", suffixes=("_reference", ""), validate="one_to_one")
            n = len(matched)
            samples = rng.integers(0, n, size=(int(resamples), n))
            for metric in ("r2", "mae_m"):
                def metric_of(real, predicted, metric=metric):
                    return evaluation.scores(real, predicted)[metric]
                estimate = (metric_of(matched["real_m"], matched["predicted_m"])
                            - metric_of(matched["real_m_reference"], matched["predicted_m_reference"]))
                resampled = np.array([metric_of(matched["real_m"].to_numpy()[s], matched["predicted_m"].to_numpy()[s])
                                      - metric_of(matched["real_m_reference"].to_numpy()[s],
                                                  matched["predicted_m_reference"].to_numpy()[s]) for s in samples])
                low, high = evaluation.percentile_interval(resampled[np.isfinite(resampled)], confidence)
                rows.append({"model": model, "test_engine": engine, "test_settled_by": settled_by, "metric": metric,
                             "difference": estimate, "low": low, "high": high, "confidence": confidence,
                             "n_resamples": int(resamples)})
    return pd.DataFrame(rows, columns=TRANSFER_BOOTSTRAP_COLUMNS)


def engine_costs(table: pd.DataFrame, stops: Mapping[int, Mapping]) -> pd.DataFrame:
    """Rows of COST_COLUMNS over each cell's paired drops; stops: drop_id -> its stop record
    (cpu_time_s, steps). Ratios against the reference cell."""
    paired = table[table["paired"]]
    rows = []
    for cell in cells_of(table):
        ids = _cell(paired, cell)["drop_id"]
        cpu = np.array([float(stops[i]["cpu_time_s"]) for i in ids])
        steps = np.array([float(stops[i]["steps"]) for i in ids])
        rows.append({"engine": cell[0], "settled_by": cell[1], "n": len(cpu), "cpu_s_mean": float(cpu.mean()),
                     "cpu_s_sd": float(cpu.std(ddof=1)) if len(cpu) > 1 else math.nan,
                     "cpu_s_min": float(cpu.min()), "cpu_s_max": float(cpu.max()), "steps_mean": float(steps.mean()),
                     "cpu_per_step_ms": 1e3 * float(cpu.sum() / steps.sum())})
    costs = pd.DataFrame(rows)
    reference = costs.iloc[0]
    costs["cpu_per_drop_ratio"] = costs["cpu_s_mean"] / reference["cpu_s_mean"]
    costs["cpu_per_step_ratio"] = costs["cpu_per_step_ms"] / reference["cpu_per_step_ms"]
    return costs[COST_COLUMNS]
