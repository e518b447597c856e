# Prediction of the maximum penetration of a circular intruder from its early trajectory:
# DEM campaign (LIGGGHTS) -> trajectories -> features -> Ridge / Random Forest -> figures -> report.
# Thin on purpose: the rules live in workflow/rules/, the logic in workflow/penetration/.

import os

from snakemake.utils import min_version

min_version("9.0")


# The default config sits beside this file, so `--directory` runs elsewhere still find it; a
# --configfile given on the command line is merged on top of it.
configfile: os.path.join(workflow.basedir, "config.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/features.smk"
include: "workflow/rules/models.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/beyond.smk"
include: "workflow/rules/intervals.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/store.smk"
include: "workflow/rules/visual.smk"


# A study's own tree, only when one is chosen (--config study=<name>).
if STUDY:

    include: "workflow/rules/study.smk"


# The paper's campaign (one shared bed) ends in the report. With independent beds
# (campaign.beds, config/independent_beds.yaml) the campaign ends at its models: the shared
# campaign's report compares the two (rule independent_beds in beyond.smk). Every output of
# every drop is asked for, so that a drop missing one (a deleted snapshot) is rerun, alone.
# With a study chosen (--config study=<name>), the study's targets instead (study.smk).
CAMPAIGN_TARGETS = dict(
    **(
        dict(report=REPORT_PDF, figures=FIGURE_FILES)
        if BED_COUNT == 1
        else dict(metrics=MODEL_METRICS, costs=rules.campaign_costs.output.summary)
    ),
    sweep=f"{RESULTS}/models/sweep.csv",
    data_package=rules.data_package.output.package,
    drops=expand(list(rules.drop.output), density_key=DENSITY_KEYS),
)


rule all:
    default_target: True
    input:
        **(MOVIE_TARGETS if MOVIE_REQUEST is not None else STUDY_TARGETS if STUDY else CAMPAIGN_TARGETS),
