# Simulation: draw the densities, settle each bed once (one for the paper), drop the intruder once per density.


rule sample_densities:
    input:
        code=script_code("sample_densities"),
    output:
        table=f"{RESULTS}/campaign/densities.csv",
    log:
        f"{RESULTS}/logs/sample_densities.log",
    resources:
        runtime=5,
        mem_mb=500,
        cpus_per_task=1,
    params:
        campaign=canonical(config["campaign"]),
    script:
        "../scripts/sample_densities.py"


rule settle_bed:
    # One rule for every bed: {bed_dir} is "bed" (the paper's shared bed) or "beds/bed_NNN".
    input:
        decks=settle_decks(config),
        code=script_code("settle_bed"),
    output:
        restart=f"{RESULTS}/{{bed_dir}}/bed.restart",
        grains=f"{RESULTS}/{{bed_dir}}/grains.csv",
        meta=f"{RESULTS}/{{bed_dir}}/bed.json",
        # Written last: sha256 and size of the three, checked by every reader of the bed.
        integrity=f"{RESULTS}/{{bed_dir}}/integrity.json",
    log:
        liggghts=f"{RESULTS}/logs/{{bed_dir}}/settle.log",
        runner=f"{RESULTS}/logs/{{bed_dir}}/settle.runner.log",
    benchmark:
        f"{RESULTS}/benchmarks/{{bed_dir}}/settle.tsv"
    resources:
        **simulation_resources(config, "settle"),
    params:
        settings=settle_settings,
    script:
        "../scripts/settle_bed.py"


rule drop:
    input:
        restart=drop_bed_file("bed.restart"),
        grains=drop_bed_file("grains.csv"),
        meta=drop_bed_file("bed.json"),
        decks=drop_decks(config),
        free_fall=lambda wildcards: CAMPAIGN_FREE_FALLS[bed_of_drop(wildcards)],
        code=script_code("drop"),
    output:
        trajectory=f"{RESULTS}/drops/rho_{{density_key}}/trajectory.txt",
        blocks=f"{RESULTS}/drops/rho_{{density_key}}/blocks.txt",
        snapshot_mid=f"{RESULTS}/drops/rho_{{density_key}}/snapshot_050ms.csv",
        snapshot_final=f"{RESULTS}/drops/rho_{{density_key}}/snapshot_final.csv",
        stop=f"{RESULTS}/drops/rho_{{density_key}}/stop.json",
        # Written last: sha256 and size of the five, checked by every reader of the drop.
        integrity=f"{RESULTS}/drops/rho_{{density_key}}/integrity.json",
    log:
        liggghts=f"{RESULTS}/logs/drops/rho_{{density_key}}.log",
        runner=f"{RESULTS}/logs/drops/rho_{{density_key}}.runner.log",
    benchmark:
        f"{RESULTS}/benchmarks/drops/rho_{{density_key}}.tsv"
    priority: heavier_first
    resources:
        **simulation_resources(config, "drop"),
    params:
        settings=identity.drop_settings(config),
    script:
        "../scripts/drop.py"


rule import_bed:
    # A bed LIGGGHTS settled, brought into LAMMPS for LAMMPS drops (simulation.engine lammps,
    # bed.settled_by liggghts): exported with every digit and at rest in LAMMPS again.
    input:
        restart=f"{RESULTS}/{{bed_folder}}/bed.restart",
        meta=f"{RESULTS}/{{bed_folder}}/bed.json",
        integrity=f"{RESULTS}/{{bed_folder}}/integrity.json",
        decks=LAMMPS_IMPORT_DECKS,
        code=script_code("bed_into_engine"),
    output:
        restart=f"{RESULTS}/{{bed_folder}}/{engines.IMPORTED_BED_FOLDER}/bed.restart",
        grains=f"{RESULTS}/{{bed_folder}}/{engines.IMPORTED_BED_FOLDER}/grains.csv",
        meta=f"{RESULTS}/{{bed_folder}}/{engines.IMPORTED_BED_FOLDER}/bed.json",
        integrity=f"{RESULTS}/{{bed_folder}}/{engines.IMPORTED_BED_FOLDER}/integrity.json",
    log:
        engine=f"{RESULTS}/logs/{{bed_folder}}/{engines.IMPORTED_BED_FOLDER}/import.log",
        runner=f"{RESULTS}/logs/{{bed_folder}}/{engines.IMPORTED_BED_FOLDER}/import.runner.log",
    benchmark:
        f"{RESULTS}/benchmarks/{{bed_folder}}/{engines.IMPORTED_BED_FOLDER}/import.tsv"
    wildcard_constraints:
        bed_folder=f"{BED_DIR_PATTERN}|store/beds/{identity.DIGEST_PATTERN}",
    resources:
        **simulation_resources(config, "settle"),
    params:
        into="lammps",
        settings=lambda wildcards: imported_bed_settings(wildcards.bed_folder),
    script:
        "../scripts/bed_into_engine.py"


rule export_bed:
    # A bed LAMMPS settled, brought into LIGGGHTS for LIGGGHTS drops (simulation.engine liggghts,
    # bed.settled_by lammps): written with every digit and at rest in LIGGGHTS again.
    input:
        restart=f"{RESULTS}/{{bed_folder}}/bed.restart",
        meta=f"{RESULTS}/{{bed_folder}}/bed.json",
        integrity=f"{RESULTS}/{{bed_folder}}/integrity.json",
        decks=LIGGGHTS_EXPORT_DECKS,
        code=script_code("bed_into_engine"),
    output:
        restart=f"{RESULTS}/{{bed_folder}}/{engines.EXPORTED_BED_FOLDER}/bed.restart",
        grains=f"{RESULTS}/{{bed_folder}}/{engines.EXPORTED_BED_FOLDER}/grains.csv",
        meta=f"{RESULTS}/{{bed_folder}}/{engines.EXPORTED_BED_FOLDER}/bed.json",
        integrity=f"{RESULTS}/{{bed_folder}}/{engines.EXPORTED_BED_FOLDER}/integrity.json",
    log:
        engine=f"{RESULTS}/logs/{{bed_folder}}/{engines.EXPORTED_BED_FOLDER}/export.log",
        runner=f"{RESULTS}/logs/{{bed_folder}}/{engines.EXPORTED_BED_FOLDER}/export.runner.log",
    benchmark:
        f"{RESULTS}/benchmarks/{{bed_folder}}/{engines.EXPORTED_BED_FOLDER}/export.tsv"
    wildcard_constraints:
        bed_folder=f"{BED_DIR_PATTERN}|store/beds/{identity.DIGEST_PATTERN}",
    resources:
        **simulation_resources(config, "settle"),
    params:
        into="liggghts",
        settings=lambda wildcards: imported_bed_settings(wildcards.bed_folder),
    script:
        "../scripts/bed_into_engine.py"


rule free_fall:
    # The intruder's fall before its first contact, run once for every drop from one bed and
    # release point with the same settings (drop.shared_free_fall); the drops resume from it.
    input:
        restart=f"{RESULTS}/{{bed_folder}}/bed.restart",
        grains=f"{RESULTS}/{{bed_folder}}/grains.csv",
        meta=f"{RESULTS}/{{bed_folder}}/bed.json",
        decks=LIGGGHTS_DROP_DECKS,
        code=script_code("free_fall"),
    output:
        restart=f"{RESULTS}/{{bed_folder}}/free_falls/{{free_fall_digest}}/free_fall.restart",
        trajectory=f"{RESULTS}/{{bed_folder}}/free_falls/{{free_fall_digest}}/trajectory.txt",
        meta=f"{RESULTS}/{{bed_folder}}/free_falls/{{free_fall_digest}}/free_fall.json",
        # Written last: sha256 and size of the three, checked by every drop that resumes from it.
        integrity=f"{RESULTS}/{{bed_folder}}/free_falls/{{free_fall_digest}}/integrity.json",
    log:
        liggghts=f"{RESULTS}/logs/{{bed_folder}}/free_falls/{{free_fall_digest}}.log",
        runner=f"{RESULTS}/logs/{{bed_folder}}/free_falls/{{free_fall_digest}}.runner.log",
    benchmark:
        f"{RESULTS}/benchmarks/{{bed_folder}}/free_falls/{{free_fall_digest}}.tsv"
    wildcard_constraints:
        # A settled bed, or a LAMMPS bed brought into LIGGGHTS (its subfolder liggghts/).
        bed_folder=f"({BED_DIR_PATTERN}|store/beds/{identity.DIGEST_PATTERN})(/{engines.EXPORTED_BED_FOLDER})?",
        free_fall_digest=identity.DIGEST_PATTERN,
    resources:
        **simulation_resources(config, "drop"),
    params:
        settings=lambda wildcards: FREE_FALLS[
            f"{wildcards.bed_folder}/free_falls/{wildcards.free_fall_digest}"
        ],
    script:
        "../scripts/free_fall.py"


rule simulations:
    input:
        expand(rules.drop.output.stop, density_key=DENSITY_KEYS),


rule campaign_costs:
    # What the campaign cost (wall, CPU, memory per job), from the jobs' benchmark files.
    input:
        stops=expand(rules.drop.output.stop, density_key=DENSITY_KEYS),
        benchmarks=expand(f"{RESULTS}/benchmarks/drops/rho_{{density_key}}.tsv", density_key=DENSITY_KEYS),
        settle_benchmarks=expand(f"{RESULTS}/benchmarks/{{bed_dir}}/settle.tsv", bed_dir=BED_DIRS),
        # The settles' records (a bed brought into LAMMPS costs a few seconds more, not counted).
        beds=expand(f"{RESULTS}/{{bed_dir}}/bed.json", bed_dir=BED_DIRS),
        # The shared free falls' records, beside their integrity records (none without them).
        free_falls=[
            record.replace(RECORD_NAME, "free_fall.json")
            for records in CAMPAIGN_FREE_FALLS.values()
            for record in records
        ],
        code=script_code("campaign_costs"),
    output:
        table=f"{RESULTS}/benchmarks/drop_costs.csv",
        summary=f"{RESULTS}/benchmarks/campaign_costs.json",
    log:
        f"{RESULTS}/logs/campaign_costs.log",
    resources:
        runtime=10,
        mem_mb=1000,
        cpus_per_task=1,
    params:
        timestep_s=config["simulation"]["drop_timestep_s"] or config["simulation"]["timestep_s"],
    script:
        "../scripts/campaign_costs.py"
