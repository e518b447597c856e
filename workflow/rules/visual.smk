# Seeing a drop: its visual run (the drop again, with every grain and contact force dumped), the
# movie and ParaView/OVITO files of `make movie RHO=<key>`, and the report's force network.
# The campaign's drop folders are only read: each visual run checks that it is the drop itself.
from penetration.analysis.force_chains import spread_keys
from penetration.publish.force_chain_report import FORCE_CHAIN_TEX_NAMES
from penetration.publish.movie import movie_format
from penetration.simulation.campaign import density_key

VISUAL = f"{RESULTS}/visual"
NETWORK = f"{RESULTS}/force_network"
MOVIE_FORMAT = movie_format()
# The force network needs LIGGGHTS's visual dump: a LAMMPS campaign's report goes without it.
FORCE_NETWORK = engines.engine(config) == "liggghts"
# The drops of the force-network section: lightest, heaviest, and evenly spread between.
NETWORK_KEYS = spread_keys(DENSITY_KEYS, list(CAMPAIGN["density_kg_m3"]), config["visual"]["network_drops"])


# A visual run's folder is named after the drop's folder: rho_<key> for a campaign drop,
# rho_<key>__<digest> for a study's drop in the store (--config study=<name>).
VISUAL_DROP_NAME = f"rho_{DENSITY_KEY_PATTERN}(__{identity.DIGEST_PATTERN})?"


def movie_drop_name(request):
    """The drop folder's name of `make movie RHO=<key>` (a campaign density key) or, with a study
    chosen, `make movie NAME=<study> RHO=<study key>` (a key of its plan, e.g. gap_0.01__rho_27.125)."""
    if STUDY:
        planned = {p.drop.key: p for p in STUDY_PLAN}
        if str(request) not in planned:
            raise WorkflowError(
                f"movie={request}: no drop of the study {STUDY.name} has that key "
                f"(its keys look like {next(iter(planned))}: {STUDY_DIR}/dataset/drops.csv, column study_key)"
            )
        return os.path.basename(planned[str(request)].folder)
    # --config parses 10.500 as the number 10.5: the key is its canonical form.
    key = density_key(request) if isinstance(request, (int, float)) and request > 0 else str(request)
    if key not in DENSITY_KEYS:
        raise WorkflowError(
            f"movie={request}: no drop of the campaign has the density key '{key}' "
            f"(its keys look like {DENSITY_KEYS[0]}: ls {RESULTS}/drops)"
        )
    return f"rho_{key}"


def visual_drop_plan(drop_name):
    """The drop named so: its settings, density key, and bed and drop folders relative to RESULTS."""
    if "__" not in drop_name:
        key = drop_name.removeprefix("rho_")
        bed = engines.drop_bed_folder(BED_DIRS[BED_OF_KEY.get(key, 0)], config)
        return dict(
            settings=identity.drop_settings(config), density_key=key, bed=bed, drop=f"drops/{drop_name}"
        )
    if drop_name not in STORE_DROP_PLAN:
        raise WorkflowError(
            f"visual run of {drop_name}: not a drop of the study given (--config study=<name>)"
        )
    planned = STORE_DROP_PLAN[drop_name]
    return dict(
        settings=planned.settings,
        density_key=planned.density_key,
        bed=planned.bed_folder,
        drop=planned.folder,
    )


def movie_targets(request):
    """The files of `make movie`: movie, ParaView files and OVITO's picture of that drop."""
    name = movie_drop_name(request)
    if engines.engine(visual_drop_plan(name)["settings"]) != "liggghts":
        raise WorkflowError(f"movie={request}: a LAMMPS drop has no visual dump (simulation.engine: lammps)")
    folder = f"{VISUAL}/{name}"
    return dict(
        movie=f"{folder}/movie.{MOVIE_FORMAT}",
        paraview=f"{folder}/paraview",
        ovito=f"{folder}/ovito.png",
    )


MOVIE_TARGETS = movie_targets(MOVIE_REQUEST) if MOVIE_REQUEST is not None else {}


def drop_files(plan):
    """The bed (as its engine reads it) and the finished drop folder's record of a drop."""
    bed, drop = plan["bed"], plan["drop"]
    return dict(
        restart=f"{RESULTS}/{bed}/bed.restart",
        grains=f"{RESULTS}/{bed}/grains.csv",
        meta=f"{RESULTS}/{bed}/bed.json",
        drop_record=f"{RESULTS}/{drop}/integrity.json",
    )


def visual_drop_inputs(wildcards):
    """Input function of the visual runs: by drop_name (visual_drop) or density_key (force_network)."""
    name = wildcards.drop_name if "drop_name" in wildcards.keys() else f"rho_{wildcards.density_key}"
    return drop_files(visual_drop_plan(name))


rule visual_drop:
    input:
        unpack(visual_drop_inputs),
        decks=LIGGGHTS_DROP_DECKS,
        code=script_code("visual_drop"),
    output:
        grains=f"{VISUAL}/{{drop_name}}/grains.dump",
        contacts=f"{VISUAL}/{{drop_name}}/contacts.dump",
        trajectory=f"{VISUAL}/{{drop_name}}/trajectory.txt",
        record=f"{VISUAL}/{{drop_name}}/visual.json",
        # Written last (penetration/simulation/visual.py).
        integrity=f"{VISUAL}/{{drop_name}}/integrity.json",
    log:
        liggghts=f"{RESULTS}/logs/visual/{{drop_name}}.log",
        runner=f"{RESULTS}/logs/visual/{{drop_name}}.runner.log",
    benchmark:
        f"{RESULTS}/benchmarks/visual/{{drop_name}}.tsv"
    wildcard_constraints:
        drop_name=VISUAL_DROP_NAME,
    resources:
        **simulation_resources(config, "drop"),
    params:
        settings=lambda wildcards: visual_drop_plan(wildcards.drop_name)["settings"],
        density_key=lambda wildcards: visual_drop_plan(wildcards.drop_name)["density_key"],
        interval_s=config["visual"]["interval_s"],
    script:
        "../scripts/visual_drop.py"


rule movie:
    input:
        grains=rules.visual_drop.output.grains,
        contacts=rules.visual_drop.output.contacts,
        record=rules.visual_drop.output.record,
        bed=lambda wildcards: visual_drop_inputs(wildcards)["meta"],
        code=script_code("movie"),
    output:
        movie=f"{VISUAL}/{{drop_name}}/movie.{MOVIE_FORMAT}",
    log:
        f"{RESULTS}/logs/visual/{{drop_name}}.movie.log",
    resources:
        runtime=10,
        mem_mb=3000,
        cpus_per_task=1,
    params:
        visual=config["visual"],
    script:
        "../scripts/movie.py"


rule paraview_files:
    input:
        grains=rules.visual_drop.output.grains,
        contacts=rules.visual_drop.output.contacts,
        record=rules.visual_drop.output.record,
        code=script_code("paraview_files"),
    output:
        folder=directory(f"{VISUAL}/{{drop_name}}/paraview"),
    log:
        f"{RESULTS}/logs/visual/{{drop_name}}.paraview.log",
    resources:
        runtime=10,
        mem_mb=3000,
        cpus_per_task=1,
    params:
        visual=config["visual"],
    script:
        "../scripts/paraview_files.py"


rule ovito_screenshot:
    # Opens the ParaView files in OVITO (headless, its Tachyon renderer) and saves a picture.
    input:
        folder=rules.paraview_files.output.folder,
        code=script_code("ovito_screenshot"),
    output:
        png=f"{VISUAL}/{{drop_name}}/ovito.png",
    log:
        f"{RESULTS}/logs/visual/{{drop_name}}.ovito.log",
    resources:
        runtime=5,
        mem_mb=2000,
        cpus_per_task=1,
    script:
        "../scripts/ovito_screenshot.py"


rule force_network:
    # One network drop run again with the visual dump (into a temporary folder: the dump is large)
    # and reduced to its network statistics per frame and its contacts at three instants.
    input:
        unpack(visual_drop_inputs),
        drops=f"{RESULTS}/dataset/drops.csv",
        decks=LIGGGHTS_DROP_DECKS,
        code=script_code("force_network"),
    output:
        statistics=f"{NETWORK}/rho_{{density_key}}/statistics.csv",
        instants=f"{NETWORK}/rho_{{density_key}}/instants.csv.gz",
        record=f"{NETWORK}/rho_{{density_key}}/visual.json",
    log:
        liggghts=f"{RESULTS}/logs/force_network/rho_{{density_key}}.log",
        runner=f"{RESULTS}/logs/force_network/rho_{{density_key}}.runner.log",
    benchmark:
        f"{RESULTS}/benchmarks/force_network/rho_{{density_key}}.tsv"
    resources:
        **simulation_resources(config, "drop"),
    params:
        settings=identity.drop_settings(config),
        visual=config["visual"],
        window_s=config["features"]["main_window_s"],
    script:
        "../scripts/force_network.py"


rule force_chains:
    # The network drops together: their chain depth and y at the end of the window against d_pen.
    input:
        statistics=expand(rules.force_network.output.statistics, density_key=NETWORK_KEYS),
        instants=expand(rules.force_network.output.instants, density_key=NETWORK_KEYS),
        drops=f"{RESULTS}/dataset/drops.csv",
        features=f"{RESULTS}/dataset/features.csv",
        code=script_code("force_chains"),
    output:
        drops=f"{NETWORK}/drops.csv",
        summary=f"{NETWORK}/summary.json",
    log:
        f"{RESULTS}/logs/force_network/force_chains.log",
    resources:
        runtime=5,
        mem_mb=2000,
        cpus_per_task=1,
    params:
        density_keys=NETWORK_KEYS,
        window_s=config["features"]["main_window_s"],
        early_offset_s=config["visual"]["early_offset_s"],
        intruder_radius_m=config["drop"]["intruder_radius_m"],
    script:
        "../scripts/force_chains.py"


def force_chain_tex_inputs(wildcards):
    """The force network's artifacts; none for a LAMMPS campaign, whose drops have no visual dump
    (the section then says so)."""
    if not FORCE_NETWORK:
        return {}
    return dict(
        summary=rules.force_chains.output.summary,
        drops=rules.force_chains.output.drops,
        records=expand(rules.force_network.output.record, density_key=NETWORK_KEYS),
    )


rule tex_force_chains:
    input:
        unpack(force_chain_tex_inputs),
        code=script_code("tex_force_chains"),
    output:
        **{name: f"{RESULTS}/report/generated/{name}.tex" for name in FORCE_CHAIN_TEX_NAMES},
    log:
        f"{RESULTS}/logs/figures/tex_force_chains.log",
    resources:
        runtime=5,
        mem_mb=500,
        cpus_per_task=1,
    params:
        excess_factor=config["visual"]["loaded_excess_factor"],
    script:
        "../scripts/tex_force_chains.py"
