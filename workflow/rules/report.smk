# The LaTeX report: generated TeX inputs (every quoted number), then latexmk.
#
# Build directory <results>/report/:
#   report.tex            copy of report/report.tex (the source stays in the repository)
#   generated/*.tex       rules tex_*: numbers.tex (macros and flags), tables, the figure list
#   build/                latexmk's auxiliary files and the PDF while it is being written
#   report.pdf            moved there only after latexmk succeeded
# Nothing else is copied: the templates (report/sections/*.tex, the paragraphs whose wording
# follows the flags; report/figures/*.tex, the floats) are found in report/ through TEXINPUTS,
# the figures in <results>/figures/ through \graphicspath.
import glob
import os

from penetration.config import read_config_file
from penetration.publish.study_sections import STUDY_SECTIONS
from penetration.study import study_path

REPORT_DIR = f"{RESULTS}/report"
REPORT_PDF = f"{REPORT_DIR}/report.pdf"
REPORT_TEMPLATES = os.path.join(workflow.basedir, "report")
REPORT_SOURCE = os.path.join(REPORT_TEMPLATES, "report.tex")
REPORT_SECTIONS = sorted(glob.glob(os.path.join(REPORT_TEMPLATES, "sections", "*.tex")))
GENERATED_TEX = ["numbers", "table_metrics", "table_features", "table_comparison"]


# The build of a report (this one, and a study's, study.smk): latexmk -cd runs pdflatex in the
# build directory, so \input{generated/...} and \graphicspath{{../figures/}} resolve there, and
# TEXINPUTS adds report/ for the templates (\input{figures/...}); -g forces a run (Snakemake
# decided one is due); the PDF appears at its final path only by a rename after success.
LATEX_BUILD = """
        cp {input.source:q} {params.build_dir:q}/report.tex
        TEXINPUTS=.:{params.templates:q}: latexmk -cd -g -pdf -interaction=nonstopmode -halt-on-error -outdir=build \
            {params.build_dir:q}/report.tex >{log:q} 2>&1
        cp {params.build_dir:q}/build/report.pdf {params.build_dir:q}/.report.pdf.partial
        mv -f {params.build_dir:q}/.report.pdf.partial {output.pdf:q}
        """


rule tex_inputs:
    input:
        metrics=f"{RESULTS}/models/window_{MAIN_WINDOW_MS:03d}ms/metrics.json",
        predictions=f"{RESULTS}/models/window_{MAIN_WINDOW_MS:03d}ms/predictions.csv",
        importances=f"{RESULTS}/models/window_{MAIN_WINDOW_MS:03d}ms/importances.csv",
        subsets=f"{RESULTS}/models/window_{MAIN_WINDOW_MS:03d}ms/subsets.csv",
        sweep=f"{RESULTS}/models/sweep.csv",
        drops=f"{RESULTS}/dataset/drops.csv",
        features=f"{RESULTS}/dataset/features.csv",
        bed=f"{RESULTS}/{DROP_BED_DIRS[0]}/bed.json",
        stops=expand(f"{RESULTS}/drops/rho_{{density_key}}/stop.json", density_key=DENSITY_KEYS),
        code=script_code("tex_inputs"),
    output:
        **{name: f"{REPORT_DIR}/generated/{name}.tex" for name in GENERATED_TEX},
    log:
        f"{RESULTS}/logs/figures/tex_inputs.log",
    resources:
        runtime=10,
        mem_mb=1000,
        cpus_per_task=1,
    params:
        # Every configuration value the report quotes, so that a change reruns the rule.
        settings=config_sections(
            "bed",
            "material",
            "simulation",
            "drop",
            "campaign",
            "features",
            "models",
            "figures",
            "liggghts",
            omit=[*ENGINE_EXECUTION_KEYS, *PAPER_MODELS_OMIT],
        ),
    script:
        "../scripts/tex_inputs.py"


rule tex_release:
    # The version on the title page: a parameter (release.py is no code input), so a new one
    # rebuilds this and the report, nothing else.
    input:
        code=script_code("tex_release"),
    output:
        tex=f"{REPORT_DIR}/generated/release.tex",
    log:
        f"{RESULTS}/logs/figures/tex_release.log",
    resources:
        runtime=5,
        mem_mb=500,
        cpus_per_task=1,
    params:
        version=VERSION,
    script:
        "../scripts/tex_release.py"


rule tex_costs:
    input:
        table=rules.campaign_costs.output.table,
        summary=rules.campaign_costs.output.summary,
        code=script_code("tex_costs"),
    output:
        tex=f"{REPORT_DIR}/generated/costs.tex",
    log:
        f"{RESULTS}/logs/figures/tex_costs.log",
    resources:
        runtime=10,
        mem_mb=1000,
        cpus_per_task=1,
    script:
        "../scripts/tex_costs.py"


rule tex_figures:
    # The figures of each report section, from the figure table (figures.smk has their rules).
    input:
        code=script_code("tex_figures"),
    output:
        tex=f"{REPORT_DIR}/generated/figures.tex",
    log:
        f"{RESULTS}/logs/figures/tex_figures.log",
    resources:
        runtime=5,
        mem_mb=500,
        cpus_per_task=1,
    params:
        figures=[(spec.name, spec.section, spec.caption_template) for spec in FIGURE_TABLE],
    script:
        "../scripts/tex_figures.py"


# The study analyses whose sections the report includes (config report.studies; the sections
# are STUDY_SECTIONS of publish/study_sections.py), each read from its study's own tree when that
# is there (`make study NAME=<name>` writes it): (study name, analysis) pairs.
REPORT_STUDIES = [
    (name, analysis)
    for name in config["report"]["studies"]
    for analysis in read_config_file(study_path(name)).get("analyses", [])
    if analysis in STUDY_SECTIONS
    and all(os.path.exists(f"{RESULTS}/studies/{name}/{part}") for part in STUDY_SECTIONS[analysis].files)
]


rule tex_studies:
    input:
        code=script_code("tex_studies"),
    output:
        tex=f"{REPORT_DIR}/generated/studies.tex",
    log:
        f"{RESULTS}/logs/figures/tex_studies.log",
    resources:
        runtime=5,
        mem_mb=500,
        cpus_per_task=1,
    params:
        studies=REPORT_STUDIES,
        # From the report's build directory, where latexmk runs.
        tree=os.path.relpath(f"{RESULTS}/studies", REPORT_DIR),
    script:
        "../scripts/tex_studies.py"


rule report:
    input:
        source=REPORT_SOURCE,
        # TeX templates beside report.tex: the prose (sections/), the figures' floats and their
        # placement; latexmk finds them in report/ through TEXINPUTS.
        templates=[
            os.path.join(REPORT_TEMPLATES, "figure_placement.tex"),
            *(os.path.join(REPORT_TEMPLATES, spec.caption_template) for spec in FIGURE_TABLE),
            *REPORT_SECTIONS,
        ],
        figure_list=rules.tex_figures.output.tex,
        generated=list(rules.tex_inputs.output),
        costs=rules.tex_costs.output.tex,
        release=rules.tex_release.output.tex,
        figures=FIGURE_PDFS,
        # "Beyond the paper" (beyond.smk, included before this file).
        beyond_generated=BEYOND_TEX,
        studies=rules.tex_studies.output.tex,
        # Prediction intervals (intervals.smk, included before this file).
        intervals=INTERVAL_TEX,
        # The force network (visual.smk, included after this file).
        force_chains=[
            f"{REPORT_DIR}/generated/{name}.tex" for name in ("force_chains_numbers", "force_chains_table")
        ],
        study_sections=[
            f"{RESULTS}/studies/{name}/{part}"
            for name, analysis in REPORT_STUDIES
            for part in STUDY_SECTIONS[analysis].files
        ],
        study_templates=[
            os.path.join(REPORT_TEMPLATES, "studies", f"{analysis}.tex") for analysis in STUDY_SECTIONS
        ],
    output:
        pdf=REPORT_PDF,
    log:
        f"{RESULTS}/logs/figures/report.log",
    resources:
        runtime=20,
        mem_mb=2000,
        cpus_per_task=1,
    params:
        build_dir=REPORT_DIR,
        templates=REPORT_TEMPLATES,
    shell:
        LATEX_BUILD
