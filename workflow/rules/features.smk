# From raw drop output to the dataset: parsed trajectories, labels, contact times, features.


rule parse_trajectory:
    input:
        raw=rules.drop.output.trajectory,
        # The stop record says how long the drop ran: a shorter trajectory is refused.
        stop=rules.drop.output.stop,
        code=script_code("parse_trajectory"),
    output:
        trajectory=f"{RESULTS}/trajectories/rho_{{density_key}}.csv.gz",
    log:
        f"{RESULTS}/logs/parse/rho_{{density_key}}.log",
    resources:
        runtime=10,
        mem_mb=1000,
        cpus_per_task=1,
    params:
        output_interval_s=config["simulation"]["output_interval_s"],
    script:
        "../scripts/parse_trajectory.py"


rule build_dataset:
    input:
        campaign=rules.sample_densities.output.table,
        grains=[f"{RESULTS}/{folder}/grains.csv" for folder in DROP_BED_DIRS],
        beds=[f"{RESULTS}/{folder}/bed.json" for folder in DROP_BED_DIRS],
        trajectories=expand(rules.parse_trajectory.output.trajectory, density_key=DENSITY_KEYS),
        stops=expand(rules.drop.output.stop, density_key=DENSITY_KEYS),
        code=script_code("build_dataset"),
    output:
        drops=f"{RESULTS}/dataset/drops.csv",
        features=f"{RESULTS}/dataset/features.csv",
        summary=f"{RESULTS}/dataset/summary.json",
    log:
        f"{RESULTS}/logs/build_dataset.log",
    resources:
        runtime=30,
        mem_mb=4000,
        cpus_per_task=1,
    params:
        settings=config_sections("features", "simulation", "drop"),
        bed_dirs=BED_DIRS,
    script:
        "../scripts/build_dataset.py"


rule data_package:
    # The dataset as a Frictionless Data Package beside it: every table and column described from
    # the vocabulary, with the licence, the provenance and the files' sha256 (publish/data_package.py).
    input:
        drops=rules.build_dataset.output.drops,
        features=rules.build_dataset.output.features,
        trajectories=expand(rules.parse_trajectory.output.trajectory, density_key=DENSITY_KEYS),
        beds=[f"{RESULTS}/{folder}/bed.json" for folder in DROP_BED_DIRS],
        stops=expand(rules.drop.output.stop, density_key=DENSITY_KEYS),
        code=script_code("data_package"),
    output:
        package=f"{RESULTS}/{DATA_PACKAGE_FILE}",
    log:
        f"{RESULTS}/logs/data_package.log",
    resources:
        runtime=10,
        mem_mb=1000,
        cpus_per_task=1,
    params:
        # The version is a label (release.py is no code input): as a parameter, a new one reruns this.
        version=VERSION,
        settings=config_sections(*DATASET_SECTIONS, omit=ENGINE_EXECUTION_KEYS),
        # By the folder each bed was settled in (a LAMMPS campaign's drops read it from bed/lammps/).
        bed_seeds={
            folder: settle_settings_of_bed(
                identity.settle_settings(config), bed_id_of_dir(folder), BED_COUNT
            )["bed"]["seed"]
            for folder in BED_DIRS
        },
    script:
        "../scripts/data_package.py"
