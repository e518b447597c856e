"""Snakemake adapter: a study's per-level and per-cell statistics and model scores
(penetration.learning.study_comparison)."""
import pandas as pd

from penetration.learning import models, study_comparison
from penetration.runtime import logged, read_json
from penetration.vocabulary import WINDOW_ORIGINS, read_drops, read_features


def main(snakemake):
    with logged(snakemake.log[0]) as log:
        drops, features = read_drops(snakemake.input.drops), read_features(snakemake.input.features)
        summary = read_json(snakemake.input.summary)
        floor = study_comparison.chaos_floor(read_json(snakemake.input.noise_floor))
        labels = [f["label"] for f in summary["factors"]]
        level_factors = [f["label"] for f in summary["factors"] if f["key"] != snakemake.params.density_factor]
        levels, scores, twins, cells, differences, pooled = [], [], [], [], [], []
        uncertainty = snakemake.params.settings["beyond"]["uncertainty"]
        for origin in WINDOW_ORIGINS:
            if not (features["window_origin"] == origin).any():
                continue
            table = study_comparison.study_table(drops, features, snakemake.params.window_s, origin)
            levels.append(study_comparison.level_statistics(table, labels, floor, origin))
            cells.append(study_comparison.cell_statistics(table, labels, origin))
            differences.append(study_comparison.cell_differences(cells[-1], labels, snakemake.params.references, floor))
            pooled.append(study_comparison.pooled_spread(cells[-1]))
            scores.append(study_comparison.model_scores(table, level_factors, snakemake.params.models, origin))
            twins.append(study_comparison.paired_differences(
                drops, features, snakemake.params.window_s, origin, floor, int(uncertainty["bootstrap_resamples"]),
                int(uncertainty["seed"]), float(uncertainty["confidence"])))
            log.info("%s windows: %d drops, %d score rows", origin, len(table), len(scores[-1]))
        models.write_csv(snakemake.output.levels, pd.concat(levels, ignore_index=True))
        models.write_csv(snakemake.output.scores, pd.concat(scores, ignore_index=True))
        models.write_csv(snakemake.output.twins, pd.concat(twins, ignore_index=True))
        models.write_csv(snakemake.output.cells, pd.concat(cells, ignore_index=True))
        models.write_csv(snakemake.output.cell_differences, pd.concat(differences, ignore_index=True))
        models.write_csv(snakemake.output.pooled_spread, pd.concat(pooled, ignore_index=True))


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
