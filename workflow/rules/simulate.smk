# Simulation: draw the densities, settle the bed once, drop the intruder once per density.

SIMULATION_SECTIONS = ("liggghts", "bed", "material", "simulation")


rule sample_densities:
    output:
        table=f"{RESULTS}/campaign/densities.csv",
    params:
        campaign=canonical(config["campaign"]),
    log:
        f"{RESULTS}/logs/sample_densities.log",
    input:
        code=package_files("campaign", "runtime"),
    resources:
        runtime=5,
        mem_mb=500,
        cpus_per_task=1,
    script:
        "../scripts/sample_densities.py"


rule settle_bed:
    input:
        deck=DECKS / "in.settle",
        common=DECKS / "common.in",
        code=package_files("liggghts", "dumps", "steps", "runtime"),
    output:
        restart=f"{RESULTS}/bed/bed.restart",
        grains=f"{RESULTS}/bed/grains.csv",
        meta=f"{RESULTS}/bed/bed.json",
    params:
        # The drops' time step does not change the bed.
        settings=config_sections(*SIMULATION_SECTIONS, omit=["simulation.drop_timestep_s"]),
    log:
        liggghts=f"{RESULTS}/logs/settle.log",
        runner=f"{RESULTS}/logs/settle.runner.log",
    benchmark:
        f"{RESULTS}/benchmarks/settle.tsv"
    resources:
        **simulation_resources(config, "settle"),
    script:
        "../scripts/settle_bed.py"


rule drop:
    input:
        restart=rules.settle_bed.output.restart,
        grains=rules.settle_bed.output.grains,
        meta=rules.settle_bed.output.meta,
        deck=DECKS / "in.drop",
        common=DECKS / "common.in",
        code=package_files("liggghts", "dumps", "steps", "runtime", "campaign"),
    output:
        trajectory=f"{RESULTS}/drops/rho_{{density_key}}/trajectory.txt",
        blocks=f"{RESULTS}/drops/rho_{{density_key}}/blocks.txt",
        snapshot_mid=f"{RESULTS}/drops/rho_{{density_key}}/snapshot_050ms.csv",
        snapshot_final=f"{RESULTS}/drops/rho_{{density_key}}/snapshot_final.csv",
        stop=f"{RESULTS}/drops/rho_{{density_key}}/stop.json",
    params:
        settings=config_sections(*SIMULATION_SECTIONS, "drop", omit=["drop.capped_drops"]),
    log:
        liggghts=f"{RESULTS}/logs/drops/rho_{{density_key}}.log",
        runner=f"{RESULTS}/logs/drops/rho_{{density_key}}.runner.log",
    benchmark:
        f"{RESULTS}/benchmarks/drops/rho_{{density_key}}.tsv"
    resources:
        **simulation_resources(config, "drop"),
    script:
        "../scripts/run_drop.py"


rule simulations:
    input:
        expand(rules.drop.output.stop, density_key=DENSITY_KEYS),


rule campaign_costs:
    # What the campaign cost (wall, CPU, memory per job), from the jobs' benchmark files.
    input:
        stops=expand(rules.drop.output.stop, density_key=DENSITY_KEYS),
        benchmarks=expand(f"{RESULTS}/benchmarks/drops/rho_{{density_key}}.tsv", density_key=DENSITY_KEYS),
        settle_benchmark=f"{RESULTS}/benchmarks/settle.tsv",
        bed=rules.settle_bed.output.meta,
        code=package_files("costs", "dataset", "dumps", "runtime", "campaign", "features"),
    output:
        table=f"{RESULTS}/benchmarks/drop_costs.csv",
        summary=f"{RESULTS}/benchmarks/campaign_costs.json",
    params:
        timestep_s=config["simulation"]["drop_timestep_s"] or config["simulation"]["timestep_s"],
    log:
        f"{RESULTS}/logs/campaign_costs.log",
    resources:
        runtime=10,
        mem_mb=1000,
        cpus_per_task=1,
    script:
        "../scripts/collect_costs.py"
