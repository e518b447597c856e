"""Snakemake adapter: a study's model scores on its drops against their twins
(penetration.learning.study_comparison.twin_scores), for both window origins."""
import pandas as pd

from penetration.learning import evaluation, models, study_comparison
from penetration.runtime import logged, read_json
from penetration.vocabulary import WINDOW_ORIGINS, read_drops, read_features


def main(snakemake):
    with logged(snakemake.log[0]) as log:
        i, p = snakemake.input, snakemake.params
        drops, features = read_drops(i.drops), read_features(i.features)
        hyperparameters = evaluation.hyperparameters_of(read_json(i.metrics))
        tables = {name: [] for name in ("scores", "bootstrap", "ranking")}
        for origin in WINDOW_ORIGINS:
            if not (features["window_origin"] == origin).any():
                continue
            result = study_comparison.twin_scores(drops, features, p.window_s, origin, hyperparameters,
                                                  p.settings["beyond"]["uncertainty"], int(p.random_state))
            for name, table in result.items():
                tables[name].append(table)
            log.info("%s windows: %d score rows", origin, len(result["scores"]))
        for name, parts in tables.items():
            models.write_csv(snakemake.output[name], pd.concat(parts, ignore_index=True))


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
