"""LAMMPS as the second engine, end to end on the reduced bed: the reduced campaign run by
Snakemake with simulation.engine lammps (the workflow's own rules, dataset, models and report
numbers, changed in nothing), against the LIGGGHTS run of conftest.reduced_run on the same bed;
and a bed of the same statistics settled in LAMMPS from scratch. The run ends at the report's
numbers (tex_inputs): the figures and the LaTeX build after them read no engine-specific file,
and conftest.reduced_run builds them; stopping there keeps `make test` under 25 minutes."""
import hashlib
import json
import shutil
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
import yaml

from penetration.config import load_workflow_config
from penetration.publish.report import parse_flags, parse_macros, tex_number
from penetration.runtime import check_against_record
from penetration.simulation import lammps, liggghts

pytestmark = [pytest.mark.integration, pytest.mark.e2e]

from conftest import REDUCED, REPO  # noqa: E402
from test_workflow import planned_jobs  # noqa: E402

OVERLAY = {"results_dir": "results/reduced_lammps", "simulation": {"engine": "lammps"},
           "drop": {"shared_free_fall": False}}


def sha256(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.fixture(scope="module")
def lammps_run(reduced_run, tmp_path_factory):
    """The reduced campaign on LAMMPS, from scratch, -j2, as `make CONFIG=...` runs it, up to the
    report's numbers and its data package."""
    workdir = tmp_path_factory.mktemp("reduced_lammps")
    overlay = workdir / "lammps.yaml"
    overlay.write_text(json.dumps(OVERLAY))
    result = subprocess.run([sys.executable, "-m", "snakemake", "--snakefile", str(REPO / "Snakefile"),
                             "--directory", str(workdir), "--configfile", str(REDUCED), str(overlay), "-j2",
                             "--", "tex_inputs", "data_package"],
                            capture_output=True, text=True)
    if result.returncode != 0:
        raise AssertionError(f"reduced LAMMPS run failed:\n{result.stdout[-3000:]}\n{result.stderr[-5000:]}")
    liggghts_dir, config = reduced_run
    return {"lammps": workdir / OVERLAY["results_dir"], "liggghts": liggghts_dir / config["results_dir"],
            "config": load_workflow_config(REDUCED, overrides=OVERLAY)}


def test_the_lammps_campaign_drops_on_the_liggghts_bed_brought_into_lammps(lammps_run):
    ours, theirs, config = lammps_run["lammps"], lammps_run["liggghts"], lammps_run["config"]
    # The same LIGGGHTS settle (seeded), then the same bed in LAMMPS: at rest, where it was.
    assert sha256(ours / "bed" / "bed.restart") == sha256(theirs / "bed" / "bed.restart")
    imported = json.loads((ours / "bed" / "lammps" / "bed.json").read_text())
    source = json.loads((theirs / "bed" / "bed.json").read_text())
    check_against_record(ours / "bed" / "lammps" / "bed.restart")
    assert imported["engine"] == "lammps" and imported["settled_by"] == "liggghts"
    assert imported["engine_version"].startswith("LAMMPS (")
    assert imported["kinetic_energy_J"] < config["bed"]["ke_threshold_rest_J"]
    # Its contact history stays behind, so the bed gives a little, but only a little.
    assert imported["max_grain_displacement_m"] < 0.25 * source["grain_radius_min_m"]
    assert abs(imported["y_sup_m"] - source["y_sup_m"]) < 1e-5
    drops = sorted((ours / "drops").glob("rho_*"))
    keys = pd.read_csv(ours / "campaign" / "densities.csv", dtype={"density_key": str})["density_key"]
    assert [d.name for d in drops] == sorted(f"rho_{key}" for key in keys)  # the campaign's (no extra drop)
    for folder in drops:
        assert sorted(p.name for p in folder.iterdir()) == sorted(p.name for p in (theirs / "drops" / folder.name).iterdir())
        stop = json.loads((folder / "stop.json").read_text())
        assert stop["engine"] == "lammps" and "shared_free_fall_steps" not in stop
        for name in liggghts.DROP_OUTPUT_NAMES.values():
            check_against_record(folder / name)


def test_everything_after_the_drops_reads_them_as_liggghts_drops_and_the_report_says_lammps(lammps_run):
    ours, theirs, config = lammps_run["lammps"], lammps_run["liggghts"], lammps_run["config"]
    tables = {}
    for engine, tree in (("lammps", ours), ("liggghts", theirs)):
        drops = pd.read_csv(tree / "dataset" / "drops.csv", dtype={"density_key": str}).set_index("density_key")
        features = pd.read_csv(tree / "dataset" / "features.csv", dtype={"density_key": str})
        tables[engine] = drops, features[features["window_s"] == config["features"]["main_window_s"]].set_index("density_key")
    (drops, features), (their_drops, their_features) = tables["lammps"], tables["liggghts"]
    assert list(drops.columns) == list(their_drops.columns) and list(features.columns) == list(their_features.columns)
    # Its depths against its own bed (the one in LAMMPS), the same falls onto the same grains: the
    # same first contact, and at 50 ms the intruder within a quarter of a grain diameter.
    y_sup = json.loads((ours / "bed" / "lammps" / "bed.json").read_text())["y_sup_m"]
    assert np.allclose(drops["bed_y_sup_m"], y_sup, rtol=1e-10, atol=0)  # drops.csv keeps 10 digits
    assert (drops["contact_time_kinematic_s"] == their_drops.loc[drops.index, "contact_time_kinematic_s"]).all()
    assert np.abs(features["y_m"] - their_features.loc[features.index, "y_m"]).max() < 0.25 * config["bed"]["grain_diameter_mean_m"]
    numbers = parse_macros((ours / "report" / "generated" / "numbers.tex").read_text())
    their_numbers = parse_macros((theirs / "report" / "generated" / "numbers.tex").read_text())
    assert numbers["DropEngine"] == "LAMMPS" and numbers["DropCodeVersion"].startswith("LAMMPS (")
    assert their_numbers["DropEngine"] == "LIGGGHTS"
    # Its data package names the engine that made the drops, and the bed's seed by the folder it was settled in.
    provenance = json.loads((ours / "datapackage.json").read_text())["provenance"]
    assert any(version.startswith("LAMMPS (") for version in provenance["engine_versions"]), provenance
    assert provenance["bed_seeds"] == {"bed": config["bed"]["seed"]}
    text = (ours / "report" / "generated" / "numbers.tex").read_text()
    assert "\\EngineLammpstrue" in text and "\\BedImportedtrue" in text and "\\HookeTabletrue" not in text


@pytest.fixture(scope="module")
def engine_study(reduced_run, tmp_path_factory):
    """A cross-engine study on a copy of the reduced campaign (studies/cross_engine.yaml in
    small): each engine on the campaign's bed (LIGGGHTS's drops are the campaign's own, reused)
    and on a bed LAMMPS settles itself; three paired densities and a pair of replicates at a
    fourth; run by Snakemake to the study's report."""
    source, config = reduced_run
    workdir = tmp_path_factory.mktemp("engine_study") / "work"
    shutil.copytree(source, workdir, symlinks=True)
    results = workdir / config["results_dir"]
    campaign = pd.read_csv(results / "dataset" / "drops.csv", dtype={"density_key": str})
    # Drops that stop before the reduced config's block cap (a capped drop is left out).
    slowed = list(campaign.loc[campaign["stop_reason"] == "slowed", "density_key"])
    keys, replicated = slowed[:3], float(slowed[3])
    paired = [float(k) for k in keys]
    study = {"description": "the engines in small",
             "factors": [{"key": "simulation.engine", "label": "engine", "values": ["liggghts", "lammps"]},
                         {"key": "bed.settled_by", "label": "bed", "values": ["liggghts", "lammps"]},
                         {"key": "density_kg_m3", "label": "rho", "values": [*paired, replicated]}],
             "replicates": {"release_x_offsets_um": [0, 1]},
             "design": {"kind": "table", "rows": [
                 {"engine": ["liggghts", "lammps"], "bed": ["liggghts", "lammps"], "rho": paired, "dx": [0]},
                 {"engine": ["liggghts", "lammps"], "bed": ["liggghts", "lammps"], "rho": replicated}]},
             "analyses": ["engine_comparison"]}
    path = tmp_path_factory.mktemp("studies") / "toy_engines.yaml"
    path.write_text(yaml.safe_dump(study))
    command = [sys.executable, "-m", "snakemake", "--snakefile", str(REPO / "Snakefile"), "--directory",
               str(workdir), "--configfile", str(REDUCED), "--config", f"study={path}"]
    dry = subprocess.run([*command, "-n"], capture_output=True, text=True)
    result = subprocess.run([*command, "-j2"], capture_output=True, text=True)
    if result.returncode != 0:
        raise AssertionError(f"engine study failed:\n{result.stdout[-3000:]}\n{result.stderr[-5000:]}")
    return {"results": results, "tree": results / "studies" / "toy_engines", "config": config, "keys": keys,
            "dry": dry.stdout + dry.stderr}


def test_a_study_runs_each_drop_in_its_engine_on_the_bed_that_engine_reads(engine_study):
    results, tree = engine_study["results"], engine_study["tree"]
    drops = pd.read_csv(tree / "dataset" / "drops.csv", dtype={"density_key": str})
    assert len(drops) == 4 * (3 + 2)
    liggghts_drops = drops[drops["level_engine"] == "liggghts"]
    # LIGGGHTS's unshifted drops on its bed at the campaign's densities are the campaign's own.
    on_campaign_bed = liggghts_drops[liggghts_drops["level_bed"] == "liggghts"]
    reused = on_campaign_bed[on_campaign_bed["density_key"].isin(engine_study["keys"])]
    assert reused["in_campaign"].all() and len(reused) == 3
    assert drops["included"].all()
    assert "settle_bed" not in engine_study["dry"] and "rule store_settle" in engine_study["dry"]
    # Each bed in the other engine: the campaign's brought into LAMMPS, LAMMPS's into LIGGGHTS.
    imported = drops[(drops["level_engine"] == "lammps") & (drops["level_bed"] == "liggghts")]
    assert set(imported["bed_folder"]) == {"bed/lammps"}
    own = drops[(drops["level_engine"] == "lammps") & (drops["level_bed"] == "lammps")]
    (own_bed,) = set(own["bed_folder"])
    assert own_bed.startswith("store/beds/") and (results / own_bed / "bed.restart").exists()
    exported = drops[(drops["level_engine"] == "liggghts") & (drops["level_bed"] == "lammps")]
    assert set(exported["bed_folder"]) == {f"{own_bed}/liggghts"}
    exported_meta = json.loads((results / own_bed / "liggghts" / "bed.json").read_text())
    check_against_record(results / own_bed / "liggghts" / "bed.restart")
    assert exported_meta["settled_by"] == "lammps" and "engine" not in exported_meta
    assert exported_meta["liggghts_version"].startswith("LIGGGHTS")
    assert exported_meta["max_grain_displacement_m"] < 0.25 * exported_meta["grain_radius_min_m"]
    for row in drops[drops["level_engine"] == "lammps"].itertuples():
        stop = json.loads((results / row.drop_folder / "stop.json").read_text())
        assert stop["engine"] == "lammps", row.study_key
    for row in liggghts_drops.itertuples():
        assert "engine" not in json.loads((results / row.drop_folder / "stop.json").read_text())
    # The bed LAMMPS settled, by the settle's criteria, from the seeded insertion.
    meta = json.loads((results / own_bed / "bed.json").read_text())
    source = json.loads((results / "bed" / "bed.json").read_text())
    bed = engine_study["config"]["bed"]
    check_against_record(results / own_bed / "bed.restart")
    assert meta["settled_by"] == "lammps" and meta["engine"] == "lammps" and meta["grain_count"] == bed["grain_count"]
    assert meta["kinetic_energy_paper_stage_J"] < bed["ke_threshold_paper_J"]
    assert meta["kinetic_energy_J"] < bed["ke_threshold_rest_J"] and meta["steps"] > meta["steps_to_paper_criterion"]
    grains = pd.read_csv(results / own_bed / "grains.csv")
    inside = (grains["x_m"] - grains["radius_m"] >= -1e-6) & (grains["x_m"] + grains["radius_m"] <= bed["box_x_m"] + 1e-6)
    assert inside.all() and (grains["y_m"] - grains["radius_m"] >= -1e-6).all()
    # Another bed than LIGGGHTS's, of the same grains packed alike: its surface within a few grains.
    assert abs(meta["packing_fraction"] - source["packing_fraction"]) < 0.03, (meta, source)
    assert abs(meta["y_sup_m"] - source["y_sup_m"]) < 4 * bed["grain_diameter_mean_m"], (meta, source)
    # The insertion is seeded: the same config, the same grains where they start.
    settled_by_lammps = load_workflow_config(REDUCED, overrides={"bed": {"settled_by": "lammps"}})
    pd.testing.assert_frame_equal(lammps.insertion(settled_by_lammps), lammps.insertion(settled_by_lammps))


def test_the_engine_comparison_pairs_the_drops_and_its_report_quotes_it(engine_study):
    tree = engine_study["tree"]
    pairs = pd.read_csv(tree / "engine_comparison" / "pairs.csv")
    contrasts = set(zip(pairs["engine"], pairs["settled_by"], pairs["against_engine"], pairs["against_settled_by"]))
    assert contrasts == {("lammps", "liggghts", "liggghts", "liggghts"), ("liggghts", "lammps", "liggghts", "liggghts"),
                         ("lammps", "lammps", "liggghts", "liggghts"), ("lammps", "lammps", "liggghts", "lammps")}
    assert (pairs["n_pairs"] == 3).all() and (pairs["chaos_df"] == 1).all()
    drops = pd.read_csv(tree / "engine_comparison" / "drops.csv", dtype={"density_key": str})
    label = pairs[(pairs["quantity"] == "penetration_depth_m") & (pairs["settled_by"] == "liggghts")
                  & (pairs["engine"] == "lammps")].iloc[0]
    same_bed = drops[drops["paired"] & (drops["settled_by"] == "liggghts")]
    paired = same_bed.pivot(index="density_key", columns="engine", values="penetration_depth_m")
    assert label["mean_difference"] == pytest.approx((paired["lammps"] - paired["liggghts"]).mean(), abs=1e-12)
    costs = pd.read_csv(tree / "engine_comparison" / "costs.csv")
    assert (costs["cpu_s_mean"] > 0).all() and costs["cpu_per_step_ratio"].iloc[0] == 1.0
    transfer = pd.read_csv(tree / "engine_comparison" / "transfer.csv")
    assert set(transfer["train_set"]) == {"campaign", "liggghts_on_liggghts", "lammps_on_liggghts", "liggghts_on_lammps",
                                          "lammps_on_lammps"}
    summary = json.loads((tree / "engine_comparison" / "summary.json").read_text())
    assert summary["engine_versions"]["lammps"].startswith("LAMMPS (")
    assert summary["beds"]["lammps_on_liggghts"]["bed_folder"] == "bed/lammps"
    assert summary["engine_versions"]["liggghts"].startswith("LIGGGHTS")
    numbers = parse_macros((tree / "report" / "generated" / "engine_numbers.tex").read_text())
    assert numbers["EnginesImportedLabelMeanMm"] == tex_number(label["mean_difference"] * 1e3, 2)
    assert numbers["EnginesPairs"] == "3"
    assert (tree / "report" / "report.pdf").stat().st_size > 20_000
    assert (tree / "figures" / "engines.png").stat().st_size > 10_000


def test_a_lammps_campaigns_report_goes_without_the_force_network(lammps_run):
    # The force network reruns drops with LIGGGHTS's visual dump: a LAMMPS campaign plans none of
    # it, and its report says nothing of it (tex_force_chains writes the section's flag, false).
    workdir = lammps_run["lammps"].parents[1]
    result = subprocess.run([sys.executable, "-m", "snakemake", "--snakefile", str(REPO / "Snakefile"),
                             "--directory", str(workdir), "--configfile", str(REDUCED), str(workdir / "lammps.yaml"),
                             "-n"], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr[-3000:]
    planned = planned_jobs(result.stdout)
    assert planned.get("report") == 1 and planned.get("tex_force_chains") == 1, planned
    assert not {"force_network", "force_chains", "figure_force_chains", "visual_drop"} & set(planned), planned
    made = subprocess.run([sys.executable, "-m", "snakemake", "--snakefile", str(REPO / "Snakefile"), "--directory",
                           str(workdir), "--configfile", str(REDUCED), str(workdir / "lammps.yaml"), "-j1",
                           "--", "tex_force_chains"], capture_output=True, text=True)
    assert made.returncode == 0, made.stderr[-3000:]
    numbers = (lammps_run["lammps"] / "report" / "generated" / "force_chains_numbers.tex").read_text()
    assert parse_flags(numbers) == {"ChainAvailable": False, "ChainAsCloseAsY": False, "ChainAllSameAsDrop": False}
