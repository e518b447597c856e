"""Snakemake adapter: the engine comparison of a study with the factor simulation.engine
(penetration.learning.engine_comparison)."""
from penetration.learning import engine_comparison as ec
from penetration.learning import evaluation, models
from penetration.runtime import logged, read_json, write_json
from penetration.vocabulary import LABEL_COLUMN, read_drops, read_features

# What a drop's row of drops.csv carries beside its engine cell and its label.
DROP_COLUMNS = ["drop_id", "study_key", "engine", "settled_by", "density_key", "density_kg_m3", "release_x_offset_m",
                "paired", "replicate", LABEL_COLUMN, "contact_time_kinematic_s", "cpu_time_s", "steps"]


def main(snakemake):
    with logged(snakemake.log[0]) as log:
        i, p, o = snakemake.input, snakemake.params, snakemake.output
        uncertainty = p.uncertainty
        table = ec.engine_table(read_drops(i.drops), read_features(i.features), p.window_s, "release", p.engine_label,
                                p.settled_by_label)
        # The stop records in plan order: a study drop's id is its index in the plan.
        stops = {drop_id: read_json(path) for drop_id, path in enumerate(i.stops)}
        campaign_drops = read_drops(i.campaign_drops)
        campaign = evaluation.campaign_table(campaign_drops, read_features(i.campaign_features), p.window_s)
        campaign = campaign.join(campaign_drops.set_index("drop_id")["density_key"]).reset_index()
        hyperparameters = evaluation.hyperparameters_of(read_json(i.metrics))
        predictions = ec.transfer_predictions(table, campaign, hyperparameters, int(uncertainty["kfold_splits"]),
                                              int(uncertainty["seed"]), int(p.random_state))
        pairs = ec.paired_differences(table)
        costs = ec.engine_costs(table, stops)
        models.write_csv(o.pairs, pairs)
        models.write_csv(o.predictions, predictions)
        models.write_csv(o.transfer, ec.transfer_scores(predictions))
        models.write_csv(o.bootstrap, ec.transfer_bootstrap(predictions, int(uncertainty["bootstrap_resamples"]),
                                                            int(uncertainty["seed"]), float(uncertainty["confidence"])))
        models.write_csv(o.costs, costs)
        # Stop records older than the CPU-time field (drops other studies ran earlier) have none.
        per_drop = table.assign(cpu_time_s=[float(stops[d].get("cpu_time_s", "nan")) for d in table["drop_id"]],
                                steps=[int(stops[d]["steps"]) for d in table["drop_id"]])
        models.write_csv(o.drops, per_drop[DROP_COLUMNS])
        bed_files = dict(zip(p.bed_folders, i.beds))
        beds = {cell: {"bed_folder": folder, **read_json(bed_files[folder])} for cell, folder in ec.cell_beds(table).items()}
        # Each engine's version, as its drops' stop records name it.
        versions = {engine: next(stops[d].get("engine_version", stops[d].get("liggghts_version"))
                                 for d in table.loc[table["engine"] == engine, "drop_id"])
                    for engine in sorted(set(table["engine"]))}
        write_json(o.summary, {"window_s": p.window_s, "engine_versions": versions, "reference": ec.cell_name(*ec.REFERENCE),
                               "cells": [ec.cell_name(*c) for c in ec.cells_of(table)], "beds": beds,
                               "paired_densities": int(table["paired"].sum() // len(ec.cells_of(table))),
                               "replicate_densities": sorted(set(table.loc[table["replicate"], "density_key"])),
                               "campaign_training_drops": int(predictions.loc[predictions["train_set"] == ec.CAMPAIGN_SET,
                                                                              "n_train"].iloc[0])})
        for row in pairs[pairs["quantity"] == LABEL_COLUMN].itertuples():
            log.info("%s on %s: d_pen - LIGGGHTS = %.3g m (z %.2f, sd ratio %.2f over %d pairs)", row.engine,
                     row.settled_by, row.mean_difference, row.z, row.sd_ratio, row.n_pairs)


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
