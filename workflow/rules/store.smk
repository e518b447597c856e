# The drops of studies (studies/<name>.yaml, penetration/study.py), chosen with
# `--config study=<name>` (`make study NAME=<name>`). A study's drop is the campaign's own where
# its settings and density are a campaign drop's (rule drop), else it is kept in the shared
# store under a digest of its settings (rules store_settle, store_drop, parse_store_trajectory),
# so two studies that need one drop read one folder, and a grown study runs only its new drops.
# The study's own tree is study.smk. Uses RESULTS, STUDY_NAME, script_code() and
# refuse_damaged_bed() (common.smk).
from penetration.simulation.identity import DIGEST_PATTERN
from penetration.study import load_study, plan, plan_table, study_path

if STUDY_NAME:
    STUDY = load_study(study_path(STUDY_NAME), config)
    STUDY_DIR = f"{RESULTS}/studies/{STUDY.name}"
    STUDY_PLAN = plan(STUDY, config)
else:
    STUDY, STUDY_DIR, STUDY_PLAN = None, None, []
# The store's drops and beds this study needs, by folder name.
STORE_DROP_PLAN = {os.path.basename(p.folder): p for p in STUDY_PLAN if not p.in_campaign}
STORE_BED_SETTINGS = {
    os.path.basename(p.settle_folder): p.bed_settings for p in STUDY_PLAN if p.settle_folder != "bed"
}
# The shared free falls of the store's drops, registered while the workflow is parsed (a
# cluster job parses it again and needs them for its free_fall job's params).
STORE_FREE_FALLS = {name: free_fall_record(p.bed_folder, p.settings) for name, p in STORE_DROP_PLAN.items()}


def planned_store_drop(wildcards):
    name = f"rho_{wildcards.density_key}__{wildcards.drop_digest}"
    if name not in STORE_DROP_PLAN:
        raise WorkflowError(f"store drop {name} is not a drop of the study given (--config study=<name>)")
    return STORE_DROP_PLAN[name]


def store_drop_bed_file(name):
    """Input function of store_drop: one file of the bed the planned drop falls on (as its
    engine reads it: a LIGGGHTS bed brought into LAMMPS is <bed>/lammps, rule import_bed)."""
    return lambda wildcards: f"{RESULTS}/{planned_store_drop(wildcards).bed_folder}/{name}"


def planned_store_bed(wildcards):
    if wildcards.bed_digest not in STORE_BED_SETTINGS:
        raise WorkflowError(
            f"store bed {wildcards.bed_digest} is not a bed of the study given (--config study=<name>)"
        )
    return STORE_BED_SETTINGS[wildcards.bed_digest]


STORE_RESOURCES_CONFIG = STUDY.config if STUDY else config
# A damaged store bed is refused, as the campaign's bed is (common.smk): re-settling it would
# rerun every drop on it.
for _bed_digest in STORE_BED_SETTINGS if workflow.is_main_process else []:
    refuse_damaged_bed(f"store/beds/{_bed_digest}")


rule store_settle:
    input:
        decks=lambda wildcards: settle_decks(planned_store_bed(wildcards)),
        code=script_code("settle_bed"),
    output:
        restart=f"{RESULTS}/store/beds/{{bed_digest}}/bed.restart",
        grains=f"{RESULTS}/store/beds/{{bed_digest}}/grains.csv",
        meta=f"{RESULTS}/store/beds/{{bed_digest}}/bed.json",
        integrity=f"{RESULTS}/store/beds/{{bed_digest}}/integrity.json",
    log:
        liggghts=f"{RESULTS}/logs/store/beds/{{bed_digest}}/settle.log",
        runner=f"{RESULTS}/logs/store/beds/{{bed_digest}}/settle.runner.log",
    benchmark:
        f"{RESULTS}/benchmarks/store/beds/{{bed_digest}}/settle.tsv"
    resources:
        **simulation_resources(STORE_RESOURCES_CONFIG, "settle"),
    params:
        settings=planned_store_bed,
    script:
        "../scripts/settle_bed.py"


rule store_drop:
    input:
        restart=store_drop_bed_file("bed.restart"),
        grains=store_drop_bed_file("grains.csv"),
        meta=store_drop_bed_file("bed.json"),
        decks=lambda wildcards: drop_decks(planned_store_drop(wildcards).settings),
        free_fall=lambda wildcards: STORE_FREE_FALLS[os.path.basename(planned_store_drop(wildcards).folder)],
        code=script_code("drop"),
    output:
        trajectory=f"{RESULTS}/store/drops/rho_{{density_key}}__{{drop_digest}}/trajectory.txt",
        blocks=f"{RESULTS}/store/drops/rho_{{density_key}}__{{drop_digest}}/blocks.txt",
        snapshot_mid=f"{RESULTS}/store/drops/rho_{{density_key}}__{{drop_digest}}/snapshot_050ms.csv",
        snapshot_final=f"{RESULTS}/store/drops/rho_{{density_key}}__{{drop_digest}}/snapshot_final.csv",
        stop=f"{RESULTS}/store/drops/rho_{{density_key}}__{{drop_digest}}/stop.json",
        integrity=f"{RESULTS}/store/drops/rho_{{density_key}}__{{drop_digest}}/integrity.json",
    log:
        liggghts=f"{RESULTS}/logs/store/drops/rho_{{density_key}}__{{drop_digest}}.log",
        runner=f"{RESULTS}/logs/store/drops/rho_{{density_key}}__{{drop_digest}}.runner.log",
    benchmark:
        f"{RESULTS}/benchmarks/store/drops/rho_{{density_key}}__{{drop_digest}}.tsv"
    priority: heavier_first
    resources:
        **simulation_resources(STORE_RESOURCES_CONFIG, "drop"),
    params:
        settings=lambda wildcards: planned_store_drop(wildcards).settings,
    script:
        "../scripts/drop.py"


rule parse_store_trajectory:
    input:
        raw=rules.store_drop.output.trajectory,
        stop=rules.store_drop.output.stop,
        code=script_code("parse_trajectory"),
    output:
        trajectory=f"{RESULTS}/store/trajectories/rho_{{density_key}}__{{drop_digest}}.csv.gz",
    log:
        f"{RESULTS}/logs/store/parse/rho_{{density_key}}__{{drop_digest}}.log",
    resources:
        runtime=10,
        mem_mb=1000,
        cpus_per_task=1,
    params:
        output_interval_s=lambda wildcards: planned_store_drop(wildcards).settings["simulation"][
            "output_interval_s"
        ],
    script:
        "../scripts/parse_trajectory.py"


def study_files(name):
    """One file of every drop of the study (name: a drop output such as stop.json)."""
    return [f"{RESULTS}/{p.folder}/{name}" for p in STUDY_PLAN]


rule study_drops:
    # Every drop of the study, run (or reused) and parsed.
    input:
        integrity=study_files("integrity.json"),
        trajectories=[f"{RESULTS}/{p.trajectory}" for p in STUDY_PLAN],


wildcard_constraints:
    drop_digest=DIGEST_PATTERN,
    bed_digest=DIGEST_PATTERN,
