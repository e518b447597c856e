"""Adopting another campaign's drops into the store (operations/adoption.py): a drop that read
the same settings on the same bed is linked with its record; a changed source is refused."""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest
import yaml

from penetration.config import workflow_config
from penetration.operations.adoption import adopt
from penetration.runtime import RECORD_NAME
from penetration.simulation.beds import bed_seed
from penetration.simulation.records import record_state
from penetration.study import load_study, plan

pytestmark = pytest.mark.unit

REPO = Path(__file__).resolve().parents[1]
SHIPPED = REPO / "results" / "independent_beds"
KEY = "17.199"  # the first drop of the independent-bed campaign, on its bed 0


@pytest.fixture
def source(tmp_path):
    """A one-drop independent-bed campaign: the shipped first drop and its bed."""
    results = tmp_path / "source"
    shutil.copytree(SHIPPED / "drops" / f"rho_{KEY}", results / "drops" / f"rho_{KEY}")
    shutil.copytree(SHIPPED / "beds" / "bed_000", results / "beds" / "bed_000")
    # The shipped campaign's config; of its 30 drops only the first is on disk here.
    return workflow_config({"results_dir": str(results), "campaign": {"size": 30, "beds": "per_drop"}})


def study(tmp_path, seed):
    path = tmp_path / "twins.yaml"
    path.write_text(yaml.safe_dump({"description": "one drop on its own bed", "factors": [
        {"key": "bed.seed", "label": "seed", "values": [seed]},
        {"key": "density_kg_m3", "label": "rho", "values": [float(KEY)]}]}))
    config = workflow_config({"results_dir": str(tmp_path / "results")})
    return plan(load_study(path, config), config, []), config


def test_the_same_drop_on_the_same_bed_is_linked_with_its_record(tmp_path, source):
    planned, config = study(tmp_path, bed_seed(source["bed"]["seed"], 0, 30))
    report = adopt(planned, config["results_dir"], source)
    assert report.adopted == [planned[0].drop.key] and not report.refused
    target = Path(config["results_dir"]) / planned[0].folder
    assert record_state(target, ("trajectory.txt", "blocks.txt", "snapshot_050ms.csv", "snapshot_final.csv",
                                 "stop.json"))[0] == "matches"
    assert (target / "trajectory.txt").read_bytes() == (SHIPPED / "drops" / f"rho_{KEY}" / "trajectory.txt").read_bytes()
    assert (Path(config["results_dir"]) / planned[0].bed_folder / RECORD_NAME).exists()
    assert adopt(planned, config["results_dir"], source).already == [planned[0].drop.key]


def test_another_bed_is_not_the_drop_and_a_changed_source_is_refused(tmp_path, source):
    base_seed = source["bed"]["seed"]
    planned, config = study(tmp_path, bed_seed(base_seed, 1, 30))  # bed 1's seed: not this drop's bed
    assert adopt(planned, config["results_dir"], source).unmatched == [planned[0].drop.key]
    planned, config = study(tmp_path, bed_seed(base_seed, 0, 30))
    trajectory = Path(source["results_dir"]) / "drops" / f"rho_{KEY}" / "trajectory.txt"
    trajectory.write_bytes(trajectory.read_bytes().replace(b"0.", b"1.", 1))
    report = adopt(planned, config["results_dir"], source)
    assert list(report.refused) == [planned[0].drop.key] and "trajectory.txt" in report.refused[planned[0].drop.key]
    assert not (Path(config["results_dir"]) / planned[0].folder).exists()
