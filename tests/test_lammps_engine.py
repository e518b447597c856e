"""LAMMPS as the second engine, end to end on the reduced bed: the reduced campaign run by
Snakemake with simulation.engine lammps (the workflow's own rules, dataset, models and report
numbers, changed in nothing), against the LIGGGHTS run of conftest.reduced_run on the same bed;
and a bed of the same statistics settled in LAMMPS from scratch. The run ends at the report's
numbers (tex_inputs): the figures and the LaTeX build after them read no engine-specific file,
and conftest.reduced_run builds them; stopping there keeps `make test` under 25 minutes."""
import hashlib
import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from penetration.config import load_workflow_config
from penetration.publish.report import parse_macros
from penetration.runtime import RECORD_NAME, check_against_record
from penetration.simulation import lammps, liggghts

pytestmark = [pytest.mark.integration, pytest.mark.e2e]

from conftest import REDUCED, REPO  # noqa: E402

OVERLAY = {"results_dir": "results/reduced_lammps", "simulation": {"engine": "lammps"},
           "drop": {"shared_free_fall": False}}


def sha256(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.fixture(scope="module")
def lammps_run(reduced_run, tmp_path_factory):
    """The reduced campaign on LAMMPS, from scratch, -j2, as `make CONFIG=...` runs it, up to the
    report's numbers."""
    workdir = tmp_path_factory.mktemp("reduced_lammps")
    overlay = workdir / "lammps.yaml"
    overlay.write_text(json.dumps(OVERLAY))
    result = subprocess.run([sys.executable, "-m", "snakemake", "--snakefile", str(REPO / "Snakefile"),
                             "--directory", str(workdir), "--configfile", str(REDUCED), str(overlay), "-j2",
                             "--", "tex_inputs"],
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
    text = (ours / "report" / "generated" / "numbers.tex").read_text()
    assert "\\EngineLammpstrue" in text and "\\BedImportedtrue" in text and "\\HookeTabletrue" not in text


def test_lammps_settles_a_bed_of_the_same_statistics_by_the_same_criteria(lammps_run, tmp_path):
    config = load_workflow_config(REDUCED, overrides=OVERLAY | {"bed": {"settled_by": "lammps"}})
    meta = lammps.settle(config, tmp_path / "bed.restart", tmp_path / "grains.csv", tmp_path / "bed.json",
                         tmp_path / "settle.log")
    assert (tmp_path / RECORD_NAME).exists()
    check_against_record(tmp_path / "bed.restart")
    source = json.loads((lammps_run["liggghts"] / "bed" / "bed.json").read_text())
    bed = config["bed"]
    assert meta["settled_by"] == "lammps" and meta["grain_count"] == bed["grain_count"]
    assert meta["kinetic_energy_paper_stage_J"] < bed["ke_threshold_paper_J"]
    assert meta["kinetic_energy_J"] < bed["ke_threshold_rest_J"] and meta["steps"] > meta["steps_to_paper_criterion"]
    grains = pd.read_csv(tmp_path / "grains.csv")
    inside = (grains["x_m"] - grains["radius_m"] >= -1e-6) & (grains["x_m"] + grains["radius_m"] <= bed["box_x_m"] + 1e-6)
    assert inside.all() and (grains["y_m"] - grains["radius_m"] >= -1e-6).all()
    # Another bed than LIGGGHTS's, of the same grains packed alike: its surface within a few grains.
    assert abs(meta["packing_fraction"] - source["packing_fraction"]) < 0.03, (meta, source)
    assert abs(meta["y_sup_m"] - source["y_sup_m"]) < 4 * bed["grain_diameter_mean_m"], (meta, source)
    # The insertion is seeded: the same config, the same grains where they start.
    pd.testing.assert_frame_equal(lammps.insertion(config), lammps.insertion(config))
