# Beyond the paper (issue 9): Katsuragi-Durian physics baseline, extrapolation in density,
# uncertainty of every score, and the noise floor of the chaotic drops; their figures and the
# generated TeX of the report's "Beyond the paper" section.
#
# Nothing here feeds back into the paper reproduction: the campaign table, its train/test
# split and the models of models.smk are inputs only. The extra drops of
# beyond.extrapolation.densities_kg_m3 are run by the ordinary `drop` rule (any density key is
# a valid target) but are not in the campaign table, so they never enter dataset/ or models/.
# Uses RESULTS, DENSITY_KEYS, MAIN_WINDOW_MS, script_code(), config_sections() (common.smk),
# FIGURES, FIGURE_LOGS, FIGURE_DPI (figures.smk), rules.drop / rules.parse_trajectory.
import os

from penetration.publish.bed_report import BEDS_TEX_NAMES
from penetration.simulation.campaign import density_key

BEYOND = f"{RESULTS}/beyond"
BEYOND_LOGS = f"{RESULTS}/logs/beyond"
BEYOND_CFG = config["beyond"]
# Cluster resources of each analysis job (the heaviest, learning_curve, takes ~30 s here).
BEYOND_RESOURCES = dict(runtime=30, mem_mb=4000, cpus_per_task=1)
MAIN_MODELS_DIR = f"{RESULTS}/models/window_{MAIN_WINDOW_MS:03d}ms"
EXTRA_KEYS = [density_key(float(rho)) for rho in BEYOND_CFG["extrapolation"]["densities_kg_m3"]]
_overlap = sorted(set(EXTRA_KEYS) & set(DENSITY_KEYS))
if _overlap:
    raise ValueError(
        f"config key 'beyond.extrapolation.densities_kg_m3': {_overlap} are already campaign drops"
    )
CAMPAIGN_TRAJECTORIES = expand(rules.parse_trajectory.output.trajectory, density_key=DENSITY_KEYS)
BEYOND_TEX_NAMES = ["beyond_numbers", "beyond_table_models", "beyond_table_extrapolation"]
BEYOND_TEX = [f"{RESULTS}/report/generated/{name}.tex" for name in (*BEYOND_TEX_NAMES, *BEDS_TEX_NAMES)]

# The replicate drops (studies/noise_floor.yaml reproduces the shipped table) are made outside
# `make`; the noise floor
# uses them when the file exists and reports "not available" otherwise. The check runs each
# time Snakemake starts, so a members.csv that appears later is a new input and reruns the
# noise floor and what depends on it.
_members = BEYOND_CFG["noise_floor"]["members_csv"]
ENSEMBLE_MEMBERS = f"{RESULTS}/{_members}" if _members else None
ENSEMBLE_INPUT = (
    {"members": ENSEMBLE_MEMBERS} if ENSEMBLE_MEMBERS and os.path.exists(ENSEMBLE_MEMBERS) else {}
)

# The independent-bed campaign (config/independent_beds.yaml) is run by hand as well (an hour
# of settles and drops); the comparison uses its dataset when it exists, as for the members.
_independent = BEYOND_CFG["independent_beds"]["results_dir"]
INDEPENDENT_RESULTS = f"{RESULTS}/{_independent}" if _independent else None
INDEPENDENT_INPUT = (
    {
        "independent_drops": f"{INDEPENDENT_RESULTS}/dataset/drops.csv",
        "independent_features": f"{INDEPENDENT_RESULTS}/dataset/features.csv",
    }
    if INDEPENDENT_RESULTS and os.path.exists(f"{INDEPENDENT_RESULTS}/dataset/drops.csv")
    else {}
)


# Settings every study shares (all from the config, so a change reruns what it touches).
BEYOND_SETTINGS = config_sections(
    "features", "simulation", "drop", "models", "beyond", omit=PAPER_MODELS_OMIT
)


rule kd_profiles:
    input:
        drops=f"{RESULTS}/dataset/drops.csv",
        features=f"{RESULTS}/dataset/features.csv",
        bed=f"{RESULTS}/{DROP_BED_DIRS[0]}/bed.json",
        trajectories=CAMPAIGN_TRAJECTORIES,
        code=script_code("kd_profiles"),
    output:
        profiles=f"{BEYOND}/kd/profiles.csv",
    log:
        f"{BEYOND_LOGS}/kd_profiles.log",
    benchmark:
        f"{RESULTS}/benchmarks/beyond/kd_profiles.tsv"
    resources:
        **BEYOND_RESOURCES,
    params:
        settings=config_sections("features", "simulation", "drop", "beyond"),
    script:
        "../scripts/kd_profiles.py"


rule kd_baseline:
    input:
        profiles=rules.kd_profiles.output.profiles,
        drops=f"{RESULTS}/dataset/drops.csv",
        features=f"{RESULTS}/dataset/features.csv",
        bed=f"{RESULTS}/{DROP_BED_DIRS[0]}/bed.json",
        metrics=f"{MAIN_MODELS_DIR}/metrics.json",
        predictions=f"{MAIN_MODELS_DIR}/predictions.csv",
        code=script_code("kd_baseline"),
    output:
        fit=f"{BEYOND}/kd/fit.json",
        predictions=f"{BEYOND}/kd/predictions.csv",
        comparison=f"{BEYOND}/kd/comparison.csv",
    log:
        f"{BEYOND_LOGS}/kd_baseline.log",
    benchmark:
        f"{RESULTS}/benchmarks/beyond/kd_baseline.tsv"
    resources:
        **BEYOND_RESOURCES,
    params:
        settings=BEYOND_SETTINGS,
    script:
        "../scripts/kd_baseline.py"


rule extrapolation_dataset:
    input:
        trajectories=expand(rules.parse_trajectory.output.trajectory, density_key=EXTRA_KEYS),
        stops=expand(rules.drop.output.stop, density_key=EXTRA_KEYS),
        # The extra drops fall on bed 0 (penetration/simulation/beds.py).
        grains=f"{RESULTS}/{DROP_BED_DIRS[0]}/grains.csv",
        bed=f"{RESULTS}/{DROP_BED_DIRS[0]}/bed.json",
        code=script_code("extrapolation_dataset"),
    output:
        drops=f"{BEYOND}/extrapolation/dataset/drops.csv",
        features=f"{BEYOND}/extrapolation/dataset/features.csv",
    log:
        f"{BEYOND_LOGS}/extrapolation_dataset.log",
    benchmark:
        f"{RESULTS}/benchmarks/beyond/extrapolation_dataset.tsv"
    resources:
        **BEYOND_RESOURCES,
    params:
        settings=config_sections("features", "simulation", "drop"),
        densities_kg_m3=BEYOND_CFG["extrapolation"]["densities_kg_m3"],
    script:
        "../scripts/extrapolation_dataset.py"


rule extrapolation:
    input:
        profiles=rules.kd_profiles.output.profiles,
        drops=f"{RESULTS}/dataset/drops.csv",
        features=f"{RESULTS}/dataset/features.csv",
        bed=f"{RESULTS}/{DROP_BED_DIRS[0]}/bed.json",
        metrics=f"{MAIN_MODELS_DIR}/metrics.json",
        extra_drops=rules.extrapolation_dataset.output.drops,
        extra_features=rules.extrapolation_dataset.output.features,
        code=script_code("extrapolation"),
    output:
        predictions=f"{BEYOND}/extrapolation/predictions.csv",
        metrics=f"{BEYOND}/extrapolation/metrics.csv",
        details=f"{BEYOND}/extrapolation/details.json",
    log:
        f"{BEYOND_LOGS}/extrapolation.log",
    benchmark:
        f"{RESULTS}/benchmarks/beyond/extrapolation.tsv"
    resources:
        **BEYOND_RESOURCES,
    params:
        settings=BEYOND_SETTINGS,
    script:
        "../scripts/extrapolation.py"


rule bootstrap_test:
    input:
        kd=rules.kd_baseline.output.predictions,
        code=script_code("bootstrap_test"),
    output:
        bootstrap=f"{BEYOND}/uncertainty/bootstrap.csv",
    log:
        f"{BEYOND_LOGS}/bootstrap_test.log",
    benchmark:
        f"{RESULTS}/benchmarks/beyond/bootstrap_test.tsv"
    resources:
        **BEYOND_RESOURCES,
    params:
        uncertainty=canonical(BEYOND_CFG["uncertainty"]),
    script:
        "../scripts/bootstrap_test.py"


rule repeated_kfold:
    input:
        profiles=rules.kd_profiles.output.profiles,
        drops=f"{RESULTS}/dataset/drops.csv",
        features=f"{RESULTS}/dataset/features.csv",
        bed=f"{RESULTS}/{DROP_BED_DIRS[0]}/bed.json",
        metrics=f"{MAIN_MODELS_DIR}/metrics.json",
        code=script_code("repeated_kfold"),
    output:
        folds=f"{BEYOND}/uncertainty/kfold_folds.csv",
        out_of_fold=f"{BEYOND}/uncertainty/kfold_out_of_fold.csv",
        summary=f"{BEYOND}/uncertainty/kfold_summary.csv",
    log:
        f"{BEYOND_LOGS}/repeated_kfold.log",
    benchmark:
        f"{RESULTS}/benchmarks/beyond/repeated_kfold.tsv"
    resources:
        **BEYOND_RESOURCES,
    params:
        settings=BEYOND_SETTINGS,
    script:
        "../scripts/repeated_kfold.py"


rule learning_curve:
    input:
        profiles=rules.kd_profiles.output.profiles,
        drops=f"{RESULTS}/dataset/drops.csv",
        features=f"{RESULTS}/dataset/features.csv",
        bed=f"{RESULTS}/{DROP_BED_DIRS[0]}/bed.json",
        metrics=f"{MAIN_MODELS_DIR}/metrics.json",
        code=script_code("learning_curve"),
    output:
        curve=f"{BEYOND}/uncertainty/learning_curve.csv",
        summary=f"{BEYOND}/uncertainty/learning_curve_summary.csv",
    log:
        f"{BEYOND_LOGS}/learning_curve.log",
    benchmark:
        f"{RESULTS}/benchmarks/beyond/learning_curve.tsv"
    resources:
        **BEYOND_RESOURCES,
    params:
        settings=BEYOND_SETTINGS,
    script:
        "../scripts/learning_curve.py"


rule noise_floor:
    input:
        **ENSEMBLE_INPUT,
        drops=f"{RESULTS}/dataset/drops.csv",
        features=f"{RESULTS}/dataset/features.csv",
        kd=rules.kd_baseline.output.predictions,
        code=script_code("noise_floor"),
    output:
        summary=f"{BEYOND}/noise_floor/noise_floor.json",
        statistics=f"{BEYOND}/noise_floor/statistics.csv",
    log:
        f"{BEYOND_LOGS}/noise_floor.log",
    benchmark:
        f"{RESULTS}/benchmarks/beyond/noise_floor.tsv"
    resources:
        **BEYOND_RESOURCES,
    params:
        settings=BEYOND_SETTINGS,
        members_path=ENSEMBLE_MEMBERS or "",
    script:
        "../scripts/noise_floor.py"


rule independent_beds:
    # Shared bed vs one bed per drop on the twin drops of both campaigns (penetration/learning/bed_comparison.py).
    input:
        **INDEPENDENT_INPUT,
        drops=f"{RESULTS}/dataset/drops.csv",
        features=f"{RESULTS}/dataset/features.csv",
        metrics=f"{MAIN_MODELS_DIR}/metrics.json",
        noise=rules.noise_floor.output.summary,
        noise_statistics=rules.noise_floor.output.statistics,
        code=script_code("independent_beds"),
    output:
        summary=f"{BEYOND}/independent_beds/summary.json",
        paired=f"{BEYOND}/independent_beds/paired.csv",
        scores=f"{BEYOND}/independent_beds/scores.csv",
        bootstrap=f"{BEYOND}/independent_beds/bootstrap.csv",
        folds=f"{BEYOND}/independent_beds/folds.csv",
        ranking=f"{BEYOND}/independent_beds/ranking.csv",
    log:
        f"{BEYOND_LOGS}/independent_beds.log",
    benchmark:
        f"{RESULTS}/benchmarks/beyond/independent_beds.tsv"
    resources:
        **BEYOND_RESOURCES,
    params:
        settings=BEYOND_SETTINGS,
        independent_results=INDEPENDENT_RESULTS or "",
    script:
        "../scripts/independent_beds.py"


# ------------------------------------------------------------------------ figures (one each)


rule tex_independent_beds:
    input:
        summary=rules.independent_beds.output.summary,
        scores=rules.independent_beds.output.scores,
        bootstrap=rules.independent_beds.output.bootstrap,
        ranking=rules.independent_beds.output.ranking,
        code=script_code("tex_independent_beds"),
    output:
        **{name: f"{RESULTS}/report/generated/{name}.tex" for name in BEDS_TEX_NAMES},
    log:
        f"{FIGURE_LOGS}/tex_independent_beds.log",
    resources:
        **BEYOND_RESOURCES,
    script:
        "../scripts/tex_independent_beds.py"


rule tex_assessment:
    input:
        kd_fit=rules.kd_baseline.output.fit,
        kd_comparison=rules.kd_baseline.output.comparison,
        extrapolation=rules.extrapolation.output.metrics,
        extrapolation_details=rules.extrapolation.output.details,
        bootstrap=rules.bootstrap_test.output.bootstrap,
        kfold=rules.repeated_kfold.output.summary,
        curve=rules.learning_curve.output.summary,
        noise=rules.noise_floor.output.summary,
        metrics=f"{MAIN_MODELS_DIR}/metrics.json",
        code=script_code("tex_assessment"),
    output:
        **{name: f"{RESULTS}/report/generated/{name}.tex" for name in BEYOND_TEX_NAMES},
    log:
        f"{FIGURE_LOGS}/tex_assessment.log",
    resources:
        **BEYOND_RESOURCES,
    params:
        settings=BEYOND_SETTINGS,
    script:
        "../scripts/tex_assessment.py"


rule beyond:
    input:
        figure_files("assessment"),
        BEYOND_TEX,
