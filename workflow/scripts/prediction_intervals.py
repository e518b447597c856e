"""Snakemake adapter of rule prediction_intervals: an interval for every prediction of every
model, with its coverage on four sets of drops (penetration.learning.prediction_intervals)."""
import pandas as pd

from penetration.learning import evaluation, models
from penetration.learning import prediction_intervals as intervals
from penetration.runtime import logged, read_json, write_json
from penetration.vocabulary import read_drops, read_features


def main(snakemake):
    with logged(snakemake.log[0]) as log:
        i, o, settings = snakemake.input, snakemake.output, snakemake.params.settings
        window_s = float(settings["features"]["main_window_s"])
        campaign = evaluation.campaign_table(read_drops(i.drops), read_features(i.features), window_s)
        independent = (evaluation.campaign_table(read_drops(i.independent_drops),
                                                 read_features(i.independent_features), window_s)
                       if "independent_drops" in i.keys() else None)
        extra = evaluation.extra_table(read_drops(i.extra_drops), read_features(i.extra_features), window_s)
        statistics = pd.read_csv(i.noise_statistics) if read_json(i.noise).get("available") else None
        study = intervals.run(settings, campaign, read_json(i.metrics), pd.read_csv(i.predictions), independent,
                              extra, statistics, n_jobs=snakemake.threads)
        intervals.write_intervals(o.intervals, study.intervals)
        models.write_csv(o.coverage, study.coverage)
        models.write_csv(o.models, study.models)
        write_json(o.summary, study.summary)
        for row in study.coverage[study.coverage["confidence"] == max(study.summary["settings"]["confidence_levels"])
                                  ].itertuples():
            log.info("%-20s %-22s %-15s coverage %.2f width %.2f mm", row.set, row.model, row.method, row.coverage,
                     row.mean_width_m * 1e3)


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
