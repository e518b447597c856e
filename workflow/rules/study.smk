# A study's own tree, results/studies/<name>/ (included by the Snakefile only when a study is
# chosen, --config study=<name>): its dataset, the comparison of its levels, its figures and its
# report, and its analyses (impact_scaling for a drop-height study). The drops come from
# store.smk. Uses RESULTS, script_code() (common.smk), STUDY, STUDY_PLAN, study_files()
# (store.smk) and REPORT_TEMPLATES (report.smk).
from penetration.learning.impact_scaling import FLOOR_CLEARANCE_DIAMETERS
from penetration.study import (
    DENSITY_FACTOR,
    ENGINE_FACTOR,
    HEIGHT_FACTOR,
    SETTLED_BY_FACTOR,
    base_levels,
    factor_label,
)

STUDY_HAS_SCALING = "impact_scaling" in STUDY.spec["analyses"]
STUDY_HAS_ENGINES = "engine_comparison" in STUDY.spec["analyses"]
STUDY_HAS_TWINS = bool(STUDY.spec.get("twins"))
# The factors a drop's twin takes from the base config: their levels are pairs, not compared.
STUDY_TWIN_FACTORS = STUDY.spec.get("twins", {}).get("factors", [])
STUDY_BED_FOLDERS = sorted({p.bed_folder for p in STUDY_PLAN})


rule study_dataset:
    input:
        trajectories=[f"{RESULTS}/{p.trajectory}" for p in STUDY_PLAN],
        stops=study_files("stop.json"),
        grains=[f"{RESULTS}/{folder}/grains.csv" for folder in STUDY_BED_FOLDERS],
        beds=[f"{RESULTS}/{folder}/bed.json" for folder in STUDY_BED_FOLDERS],
        code=script_code("study_dataset"),
    output:
        drops=f"{STUDY_DIR}/dataset/drops.csv",
        features=f"{STUDY_DIR}/dataset/features.csv",
        summary=f"{STUDY_DIR}/dataset/summary.json",
    log:
        f"{STUDY_DIR}/logs/study_dataset.log",
    resources:
        runtime=30,
        mem_mb=4000,
        cpus_per_task=1,
    params:
        plan=plan_table(STUDY_PLAN),
        bed_folders=STUDY_BED_FOLDERS,
        settings=identity.config_sections(STUDY.config, "features", "simulation", "drop"),
        # The windows of the other origin start when the intruder falls past the study's own gap.
        reference_gap_m=STUDY.config["drop"]["gap_m"],
        factors=[{"label": f["label"], "key": f["key"]} for f in STUDY.spec["factors"]],
    script:
        "../scripts/study_dataset.py"


rule study_data_package:
    # The study's dataset as a Frictionless Data Package, as the campaign's (rule data_package).
    input:
        drops=rules.study_dataset.output.drops,
        features=rules.study_dataset.output.features,
        stops=study_files("stop.json"),
        beds=[f"{RESULTS}/{folder}/bed.json" for folder in STUDY_BED_FOLDERS],
        code=script_code("study_data_package"),
    output:
        package=f"{STUDY_DIR}/{DATA_PACKAGE_FILE}",
    log:
        f"{STUDY_DIR}/logs/study_data_package.log",
    resources:
        runtime=10,
        mem_mb=1000,
        cpus_per_task=1,
    params:
        # The version is a label (release.py is no code input): as a parameter, a new one reruns this.
        version=VERSION,
        name=STUDY.name,
        description=STUDY.spec.get("description", "").strip(),
        factors=[{"label": f["label"], "key": f["key"], "values": f["values"]} for f in STUDY.spec["factors"]],
        settings=identity.config_sections(STUDY.config, *DATASET_SECTIONS, omit=ENGINE_EXECUTION_KEYS),
        bed_seeds={p.bed_folder: p.bed_settings["bed"]["seed"] for p in STUDY_PLAN},
    script:
        "../scripts/study_data_package.py"


STUDY_RESOURCES = dict(runtime=30, mem_mb=4000, cpus_per_task=1)
STUDY_LOGS = f"{STUDY_DIR}/logs"
STUDY_SETTINGS = identity.config_sections(
    STUDY.config,
    "bed",
    "drop",
    "features",
    "simulation",
    "models",
    "beyond",
    "figures",
    omit=PAPER_MODELS_OMIT,
)


rule study_comparison:
    input:
        drops=rules.study_dataset.output.drops,
        features=rules.study_dataset.output.features,
        summary=rules.study_dataset.output.summary,
        # The chaos floor of the campaign's replicate drops ("not available" without them).
        noise_floor=f"{RESULTS}/beyond/noise_floor/noise_floor.json",
        code=script_code("study_comparison"),
    output:
        levels=f"{STUDY_DIR}/comparison/levels.csv",
        scores=f"{STUDY_DIR}/comparison/scores.csv",
        twins=f"{STUDY_DIR}/comparison/twins.csv",
        cells=f"{STUDY_DIR}/comparison/cells.csv",
        cell_differences=f"{STUDY_DIR}/comparison/cell_differences.csv",
        pooled_spread=f"{STUDY_DIR}/comparison/pooled_spread.csv",
    log:
        f"{STUDY_LOGS}/study_comparison.log",
    resources:
        **STUDY_RESOURCES,
    params:
        window_s=STUDY.config["features"]["main_window_s"],
        models=STUDY_SETTINGS.get("models"),
        density_factor=DENSITY_FACTOR,
        # Cells are compared with the cell at the base config's level (not for twinned factors).
        references={
            label: value for label, value in base_levels(STUDY).items() if label not in STUDY_TWIN_FACTORS
        },
        settings=STUDY_SETTINGS,
    script:
        "../scripts/study_comparison.py"


rule study_twin_scores:
    # The paper's models on the study's drops and on their twins, the same folds over the pairs.
    input:
        drops=rules.study_dataset.output.drops,
        features=rules.study_dataset.output.features,
        # The campaign's tuned hyperparameters, so that only the drops differ.
        metrics=f"{MAIN_MODELS_DIR}/metrics.json",
        code=script_code("study_twin_scores"),
    output:
        scores=f"{STUDY_DIR}/comparison/twin_scores.csv",
        bootstrap=f"{STUDY_DIR}/comparison/twin_bootstrap.csv",
        ranking=f"{STUDY_DIR}/comparison/twin_ranking.csv",
    log:
        f"{STUDY_LOGS}/study_twin_scores.log",
    resources:
        **STUDY_RESOURCES,
    params:
        window_s=STUDY.config["features"]["main_window_s"],
        settings=STUDY_SETTINGS,
        random_state=STUDY.config["models"]["random_state"],
    script:
        "../scripts/study_twin_scores.py"


rule study_impact_scaling:
    input:
        drops=rules.study_dataset.output.drops,
        features=rules.study_dataset.output.features,
        trajectories=rules.study_dataset.input.trajectories,
        code=script_code("study_impact_scaling"),
    output:
        fit=f"{STUDY_DIR}/impact_scaling/fit.json",
        exponents=f"{STUDY_DIR}/impact_scaling/exponents.csv",
        stopping=f"{STUDY_DIR}/impact_scaling/stopping.csv",
        kd=f"{STUDY_DIR}/impact_scaling/kd.csv",
    log:
        f"{STUDY_LOGS}/study_impact_scaling.log",
    resources:
        **STUDY_RESOURCES,
    params:
        settings=STUDY_SETTINGS,
        gap_label=factor_label(STUDY, HEIGHT_FACTOR) if STUDY_HAS_SCALING else None,
        # A drop whose lowest point came this many intruder diameters near the bottom wall felt it.
        floor_clearance_diameters=FLOOR_CLEARANCE_DIAMETERS,
    script:
        "../scripts/study_impact_scaling.py"


rule study_engine_comparison:
    # The same drops in two engines: pairs, the paper's models across engines, the cost.
    input:
        drops=rules.study_dataset.output.drops,
        features=rules.study_dataset.output.features,
        stops=study_files("stop.json"),
        beds=rules.study_dataset.input.beds,
        # The paper's models as the campaign fitted them: its drops and its tuned hyperparameters.
        campaign_drops=f"{RESULTS}/dataset/drops.csv",
        campaign_features=f"{RESULTS}/dataset/features.csv",
        metrics=f"{MAIN_MODELS_DIR}/metrics.json",
        code=script_code("study_engine_comparison"),
    output:
        drops=f"{STUDY_DIR}/engine_comparison/drops.csv",
        pairs=f"{STUDY_DIR}/engine_comparison/pairs.csv",
        predictions=f"{STUDY_DIR}/engine_comparison/transfer_predictions.csv",
        transfer=f"{STUDY_DIR}/engine_comparison/transfer.csv",
        bootstrap=f"{STUDY_DIR}/engine_comparison/transfer_bootstrap.csv",
        costs=f"{STUDY_DIR}/engine_comparison/costs.csv",
        summary=f"{STUDY_DIR}/engine_comparison/summary.json",
    log:
        f"{STUDY_LOGS}/study_engine_comparison.log",
    resources:
        **STUDY_RESOURCES,
    params:
        # The folder of each file of input beds (relative to the results folder).
        bed_folders=STUDY_BED_FOLDERS,
        window_s=STUDY.config["features"]["main_window_s"],
        engine_label=factor_label(STUDY, ENGINE_FACTOR) if STUDY_HAS_ENGINES else None,
        # Without a bed.settled_by factor every bed is LIGGGHTS's.
        settled_by_label=(
            factor_label(STUDY, SETTLED_BY_FACTOR)
            if STUDY_HAS_ENGINES and SETTLED_BY_FACTOR in [f["key"] for f in STUDY.spec["factors"]]
            else None
        ),
        uncertainty=STUDY_SETTINGS["beyond"]["uncertainty"],
        random_state=STUDY.config["models"]["random_state"],
    script:
        "../scripts/study_engine_comparison.py"


# Axis titles of the levels figure: the factor's label and its config key.
# A twinned factor (a bed seed) names the pairs; its levels are not compared.
STUDY_FACTOR_TITLES = [
    dict(label=f["label"], key=f["key"], title=f"{f['label']} ({f['key']})")
    for f in STUDY.spec["factors"]
    if f["label"] not in STUDY_TWIN_FACTORS
]


rule study_figures:
    input:
        **(
            dict(
                drops=rules.study_dataset.output.drops,
                fit=rules.study_impact_scaling.output.fit,
                stopping=rules.study_impact_scaling.output.stopping,
                kd=rules.study_impact_scaling.output.kd,
                campaign_kd=f"{RESULTS}/beyond/kd/fit.json",
            )
            if STUDY_HAS_SCALING
            else {}
        ),
        **(
            dict(
                engine_drops=rules.study_engine_comparison.output.drops,
                engine_pairs=rules.study_engine_comparison.output.pairs,
                engine_predictions=rules.study_engine_comparison.output.predictions,
            )
            if STUDY_HAS_ENGINES
            else {}
        ),
        levels=rules.study_comparison.output.levels,
        cells=rules.study_comparison.output.cells,
        noise_floor=rules.study_comparison.input.noise_floor,
        code=script_code("study_figures"),
    output:
        **(
            dict(
                scaling_pdf=f"{STUDY_DIR}/figures/scaling.pdf",
                scaling_png=f"{STUDY_DIR}/figures/scaling.png",
            )
            if STUDY_HAS_SCALING
            else {}
        ),
        **(
            dict(
                engines_pdf=f"{STUDY_DIR}/figures/engines.pdf",
                engines_png=f"{STUDY_DIR}/figures/engines.png",
            )
            if STUDY_HAS_ENGINES
            else {}
        ),
        levels_pdf=f"{STUDY_DIR}/figures/levels.pdf",
        levels_png=f"{STUDY_DIR}/figures/levels.png",
        cells_pdf=f"{STUDY_DIR}/figures/cells.pdf",
        cells_png=f"{STUDY_DIR}/figures/cells.png",
    log:
        f"{STUDY_LOGS}/study_figures.log",
    resources:
        **STUDY_RESOURCES,
    params:
        settings=STUDY_SETTINGS,
        factors=STUDY_FACTOR_TITLES,
        density_label=factor_label(STUDY, DENSITY_FACTOR),
        # The height study's drops reach the bed at different times: its levels are compared
        # over the same stretch of fall and impact (study_dataset.py).
        origin="reference_gap" if STUDY_HAS_SCALING else "release",
        gap_label=factor_label(STUDY, HEIGHT_FACTOR) if STUDY_HAS_SCALING else None,
        dpi=STUDY.config["figures"]["dpi"],
    script:
        "../scripts/study_figures.py"


STUDY_REPORT_DIR = f"{STUDY_DIR}/report"
STUDY_TEMPLATES = [
    os.path.join(REPORT_TEMPLATES, "studies", name)
    for name in ("study.tex", "impact_scaling.tex", "engine_comparison.tex")
]


rule tex_study:
    input:
        **(
            dict(
                fit=rules.study_impact_scaling.output.fit,
                exponents=rules.study_impact_scaling.output.exponents,
                stopping=rules.study_impact_scaling.output.stopping,
                kd=rules.study_impact_scaling.output.kd,
                campaign_kd=f"{RESULTS}/beyond/kd/fit.json",
            )
            if STUDY_HAS_SCALING
            else {}
        ),
        **(
            dict(
                engine_summary=rules.study_engine_comparison.output.summary,
                engine_pairs=rules.study_engine_comparison.output.pairs,
                engine_transfer=rules.study_engine_comparison.output.transfer,
                engine_bootstrap=rules.study_engine_comparison.output.bootstrap,
                engine_costs=rules.study_engine_comparison.output.costs,
            )
            if STUDY_HAS_ENGINES
            else {}
        ),
        **(
            dict(
                twin_scores=rules.study_twin_scores.output.scores,
                twin_bootstrap=rules.study_twin_scores.output.bootstrap,
            )
            if STUDY_HAS_TWINS
            else {}
        ),
        drops=rules.study_dataset.output.drops,
        summary=rules.study_dataset.output.summary,
        levels=rules.study_comparison.output.levels,
        scores=rules.study_comparison.output.scores,
        twins=rules.study_comparison.output.twins,
        cells=rules.study_comparison.output.cells,
        cell_differences=rules.study_comparison.output.cell_differences,
        pooled_spread=rules.study_comparison.output.pooled_spread,
        noise_floor=rules.study_comparison.input.noise_floor,
        code=script_code("tex_study"),
    output:
        **(
            dict(
                impact_numbers=f"{STUDY_REPORT_DIR}/generated/impact_numbers.tex",
                table_exponents=f"{STUDY_REPORT_DIR}/generated/impact_table_exponents.tex",
                table_stopping=f"{STUDY_REPORT_DIR}/generated/impact_table_stopping.tex",
            )
            if STUDY_HAS_SCALING
            else {}
        ),
        **(
            dict(
                engine_numbers=f"{STUDY_REPORT_DIR}/generated/engine_numbers.tex",
                engine_table_pairs=f"{STUDY_REPORT_DIR}/generated/engine_table_pairs.tex",
                engine_table_transfer=f"{STUDY_REPORT_DIR}/generated/engine_table_transfer.tex",
                engine_table_costs=f"{STUDY_REPORT_DIR}/generated/engine_table_costs.tex",
            )
            if STUDY_HAS_ENGINES
            else {}
        ),
        numbers=f"{STUDY_REPORT_DIR}/generated/study_numbers.tex",
        table_levels=f"{STUDY_REPORT_DIR}/generated/study_table_levels.tex",
        table_scores=f"{STUDY_REPORT_DIR}/generated/study_table_scores.tex",
        table_twins=f"{STUDY_REPORT_DIR}/generated/study_table_twins.tex",
        table_cells=f"{STUDY_REPORT_DIR}/generated/study_table_cells.tex",
        table_cell_differences=f"{STUDY_REPORT_DIR}/generated/study_table_cell_differences.tex",
    log:
        f"{STUDY_LOGS}/tex_study.log",
    resources:
        runtime=10,
        mem_mb=1000,
        cpus_per_task=1,
    params:
        name=STUDY.name,
        spec=STUDY.spec,
        window_s=STUDY.config["features"]["main_window_s"],
        features=STUDY_SETTINGS["features"],
        confidence=STUDY_SETTINGS["beyond"]["uncertainty"]["confidence"],
        uncertainty=STUDY_SETTINGS["beyond"]["uncertainty"],
        origin=rules.study_figures.params.origin,
    script:
        "../scripts/tex_study.py"


rule study_report:
    input:
        source=STUDY_TEMPLATES[0],
        templates=STUDY_TEMPLATES[1:],
        generated=list(rules.tex_study.output),
        figures=[
            rules.study_figures.output.levels_pdf,
            rules.study_figures.output.cells_pdf,
            *([rules.study_figures.output.scaling_pdf] if STUDY_HAS_SCALING else []),
            *([rules.study_figures.output.engines_pdf] if STUDY_HAS_ENGINES else []),
        ],
    output:
        pdf=f"{STUDY_REPORT_DIR}/report.pdf",
    log:
        f"{STUDY_LOGS}/study_report.log",
    resources:
        runtime=20,
        mem_mb=2000,
        cpus_per_task=1,
    params:
        build_dir=STUDY_REPORT_DIR,
        templates=REPORT_TEMPLATES,
    shell:
        # As rule report: latexmk in the build directory, the PDF in place only after success.
        LATEX_BUILD


# Everything of the study: its report, its figures and every output of every drop (so that a
# drop missing one is rerun, alone, as in rule all).
STUDY_TARGETS = dict(
    study_report=rules.study_report.output.pdf,
    data_package=rules.study_data_package.output.package,
    figures=list(rules.study_figures.output),
    drops=[f"{RESULTS}/{p.folder}/{name}" for p in STUDY_PLAN for name in (*DROP_FILES, RECORD_NAME)],
)


rule study:
    # `make study NAME=<name>`; plain `snakemake --config study=<name>` runs it too (rule all).
    input:
        **STUDY_TARGETS,
