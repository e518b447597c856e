# Prediction intervals for every drop (split conformal, CV+, the models' own) and the models
# beside the paper's two, with the coverage on the test drops, out of fold, on independent beds
# and in extrapolation (penetration/learning/prediction_intervals.py).
# Uses RESULTS, script_code(), config_sections() (common.smk), MAIN_MODELS_DIR, INDEPENDENT_INPUT,
# BEYOND_RESOURCES and the rules extrapolation_dataset and noise_floor (beyond.smk).

from penetration.publish.interval_report import INTERVAL_TEX_NAMES

INTERVALS = f"{RESULTS}/prediction_intervals"
INTERVAL_TEX = [f"{RESULTS}/report/generated/{name}.tex" for name in INTERVAL_TEX_NAMES]


rule prediction_intervals:
    input:
        **INDEPENDENT_INPUT,
        drops=f"{RESULTS}/dataset/drops.csv",
        features=f"{RESULTS}/dataset/features.csv",
        metrics=f"{MAIN_MODELS_DIR}/metrics.json",
        predictions=f"{MAIN_MODELS_DIR}/predictions.csv",
        extra_drops=rules.extrapolation_dataset.output.drops,
        extra_features=rules.extrapolation_dataset.output.features,
        noise=rules.noise_floor.output.summary,
        noise_statistics=rules.noise_floor.output.statistics,
        code=script_code("prediction_intervals"),
    output:
        intervals=f"{INTERVALS}/intervals.csv.gz",
        coverage=f"{INTERVALS}/coverage.csv",
        models=f"{INTERVALS}/models.csv",
        summary=f"{INTERVALS}/summary.json",
    log:
        f"{RESULTS}/logs/prediction_intervals/prediction_intervals.log",
    benchmark:
        f"{RESULTS}/benchmarks/prediction_intervals/prediction_intervals.tsv"
    threads: config["models"]["n_jobs"]
    resources:
        runtime=30,
        mem_mb=4000,
        cpus_per_task=config["models"]["n_jobs"],
    params:
        settings=config_sections(
            "features", "models", "beyond", "prediction_intervals", omit=["models.n_jobs"]
        ),
    script:
        "../scripts/prediction_intervals.py"


rule tex_prediction_intervals:
    input:
        coverage=rules.prediction_intervals.output.coverage,
        models=rules.prediction_intervals.output.models,
        summary=rules.prediction_intervals.output.summary,
        code=script_code("tex_prediction_intervals"),
    output:
        **{name: f"{RESULTS}/report/generated/{name}.tex" for name in INTERVAL_TEX_NAMES},
    log:
        f"{RESULTS}/logs/figures/tex_prediction_intervals.log",
    resources:
        runtime=5,
        mem_mb=500,
        cpus_per_task=1,
    script:
        "../scripts/tex_prediction_intervals.py"
