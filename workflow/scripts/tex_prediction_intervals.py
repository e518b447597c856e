"""Snakemake adapter of rule tex_prediction_intervals: the report's prediction-interval TeX
(publish/interval_report.py)."""
from penetration.publish import interval_report
from penetration.runtime import logged, read_csv, read_json


def main(snakemake):
    with logged(snakemake.log[0]) as log:
        i = snakemake.input
        outputs = {name: snakemake.output[name] for name in interval_report.INTERVAL_TEX_NAMES}
        interval_report.write_interval_tex(read_csv(i.coverage), read_csv(i.models), read_json(i.summary), outputs)
        log.info("prediction-interval TeX written")


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
