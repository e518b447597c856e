"""LAMMPS as the second engine, end to end on the reduced bed of conftest.reduced_run: the bed
LIGGGHTS settled, brought into LAMMPS (true 2D) and at rest there, then a drop on it that writes
what a LIGGGHTS drop writes, read by the workflow's own dataset code as any drop is."""
import json

import pandas as pd
import pytest

from penetration.analysis import dataset, trajectory
from penetration.config import load_config
from penetration.runtime import RECORD_NAME, check_against_record
from penetration.simulation import lammps, liggghts

pytestmark = [pytest.mark.integration, pytest.mark.e2e]

from conftest import REDUCED  # noqa: E402


@pytest.fixture(scope="module")
def imported(reduced_run, tmp_path_factory):
    workdir, config = reduced_run
    source = workdir / config["results_dir"] / "bed"
    folder = tmp_path_factory.mktemp("lammps_bed")
    meta = lammps.import_bed(config, source, folder / "bed.restart", folder / "grains.csv", folder / "bed.json",
                             folder / "import.log")
    return {"config": config, "source": source, "folder": folder, "meta": meta,
            "drops": workdir / config["results_dir"] / "drops"}


def test_a_liggghts_bed_comes_to_rest_in_lammps_where_it_was(imported):
    meta, source_meta = imported["meta"], json.loads((imported["source"] / "bed.json").read_text())
    folder = imported["folder"]
    assert (folder / RECORD_NAME).exists()
    check_against_record(folder / "bed.restart")
    assert meta["engine"] == "lammps" and meta["engine_version"].startswith("LAMMPS (")
    assert meta["kinetic_energy_J"] < imported["config"]["bed"]["ke_threshold_rest_J"]
    assert meta["relax_steps"] >= 1
    grains = pd.read_csv(folder / "grains.csv")
    assert list(grains.columns) == ["id", "x_m", "y_m", "radius_m"] and len(grains) == source_meta["grain_count"]
    # The contact history stays behind, so the bed gives a little, but only a little.
    assert meta["max_grain_displacement_m"] < 0.25 * source_meta["grain_radius_min_m"]
    assert abs(meta["y_sup_m"] - source_meta["y_sup_m"]) < 1e-5


def test_a_lammps_drop_writes_what_a_liggghts_drop_writes_and_falls_alike(imported, tmp_path):
    config = imported["config"]
    shipped = sorted(imported["drops"].glob("rho_*"))[0]
    density = float(shipped.name.removeprefix("rho_"))
    record = lammps.drop(config, density, imported["folder"], liggghts.drop_outputs(tmp_path / shipped.name),
                         tmp_path / "drop.log")
    ours = tmp_path / shipped.name
    assert sorted(p.name for p in ours.iterdir()) == sorted(p.name for p in shipped.iterdir())
    for name in liggghts.DROP_OUTPUT_NAMES.values():
        check_against_record(ours / name)
    assert record["engine"] == "lammps" and record["stop_reason"] in ("slowed", "capped")
    # The workflow's dataset code reads both drops alike.
    beds = {"liggghts": imported["source"], "lammps": imported["folder"]}
    built = {}
    for engine, folder in (("liggghts", shipped), ("lammps", ours)):
        key = dataset.density_key_of_path(folder / "stop.json")
        traj = trajectory.read_raw(folder / "trajectory.txt", config["simulation"]["output_interval_s"])
        campaign = pd.DataFrame({"drop_id": [0], "density_key": [key]})
        bed = (pd.read_csv(beds[engine] / "grains.csv"), json.loads((beds[engine] / "bed.json").read_text()))
        built[engine] = dataset.build(campaign, {key: traj}, {key: dataset.load_stop(folder / "stop.json")},
                                      {0: bed}, config)
    drops = {engine: tables[0].iloc[0] for engine, tables in built.items()}
    features = {engine: tables[1].set_index("window_s").loc[config["features"]["main_window_s"]]
                for engine, tables in built.items()}
    # The same fall onto the same grains: the same first contact and, 50 ms after the release,
    # the intruder at the same height to a fraction of a grain radius.
    assert drops["lammps"]["contact_time_kinematic_s"] == drops["liggghts"]["contact_time_kinematic_s"]
    assert abs(features["lammps"]["y_m"] - features["liggghts"]["y_m"]) < 2e-4, features
    # Deeper in, the engines may part (true 2D against quasi-2D, their sliding rules), not by much.
    depth = {engine: row["penetration_depth_m"] for engine, row in drops.items()}
    assert abs(depth["lammps"] - depth["liggghts"]) < 0.25 * depth["liggghts"] + 2e-3, depth
