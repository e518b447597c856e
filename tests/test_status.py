"""`make status` on a results folder with finished, running, failed and missing drops."""
import json
import os
import time

from penetration.operations import status
from penetration.runtime import RECORD_NAME, write_record
from penetration.simulation.campaign import campaign_table
from penetration.simulation.records import BED_FILES, DROP_FILES
from penetration.config import load_config
import pytest

pytestmark = pytest.mark.unit


def _finished_drop(folder, record):
    """Every output of a finished drop, then the integrity record (as the runner writes them)."""
    for name in ("trajectory.txt", "blocks.txt", "snapshot_050ms.csv", "snapshot_final.csv"):
        (folder / name).write_text("...")
    (folder / "stop.json").write_text(json.dumps(record))
    write_record(folder, list(DROP_FILES), {}, "test")


def _settled_bed(folder):
    folder.mkdir(parents=True)
    for name in BED_FILES:
        (folder / name).write_text("{}")
    write_record(folder, list(BED_FILES), {}, "test")


def test_a_drop_whose_outputs_differ_from_its_record_is_damaged_not_done(tmp_path):
    config = load_config("config/reduced.yaml", {"results_dir": str(tmp_path / "results")})
    keys = list(campaign_table(config["campaign"])["density_key"])
    results = tmp_path / "results"
    for key in keys[:5]:
        (results / "drops" / f"rho_{key}").mkdir(parents=True)
        _finished_drop(results / "drops" / f"rho_{key}", {"stop_reason": "slowed", "wall_time_s": 90.0})
    snapshot = results / "drops" / f"rho_{keys[1]}" / "snapshot_050ms.csv"
    snapshot.unlink()
    stop = results / "drops" / f"rho_{keys[2]}" / "stop.json"
    stop.write_text(stop.read_text()[:10])  # truncated
    trajectory = results / "drops" / f"rho_{keys[3]}" / "trajectory.txt"
    trajectory.write_text(",,,")  # same size, other bytes
    (results / "drops" / f"rho_{keys[4]}" / RECORD_NAME).unlink()
    found = status.collect(config)
    assert found.done == [keys[0]]
    assert found.damaged[keys[1]] == f"{snapshot}: missing"
    assert found.damaged[keys[2]].startswith(f"{stop}: 10 bytes, the record says ")
    assert found.damaged[keys[3]].startswith(f"{trajectory}: sha256 ") and "(same size)" in found.damaged[keys[3]]
    assert found.unrecorded == [keys[4]]
    text = status.render(found, jobs=2)
    assert "1 done, 0 running, 0 failed, 3 damaged, 1 unrecorded," in text
    assert f"damaged: {keys[1]} ({snapshot}: missing); `make` reruns this drop alone" in text
    assert f"unrecorded (no integrity record): {keys[4]}  (`make records`" in text


def test_counts_done_running_failed_and_todo(tmp_path):
    config = load_config("config/reduced.yaml", {"results_dir": str(tmp_path / "results")})
    keys = list(campaign_table(config["campaign"])["density_key"])
    results = tmp_path / "results"
    _settled_bed(results / "bed")
    logs = results / "logs" / "drops"
    logs.mkdir(parents=True)
    for key, reason, wall in ((keys[0], "slowed", 100.0), (keys[1], "capped", 300.0), (keys[2], "slowed", 200.0)):
        folder = results / "drops" / f"rho_{key}"
        folder.mkdir(parents=True)
        _finished_drop(folder, {"stop_reason": reason, "wall_time_s": wall})
    (logs / f"rho_{keys[3]}.log").write_text("LIGGGHTS ...")  # running: fresh log
    (logs / f"rho_{keys[4]}.log").write_text("LIGGGHTS ...")
    (logs / f"rho_{keys[4]}.runner.log").write_text("2026-01-01 00:00:00 ERROR failed\n")
    stale = logs / f"rho_{keys[5]}.log"  # killed: log silent for an hour, no stop record
    stale.write_text("LIGGGHTS ...")
    old = time.time() - 3600
    os.utime(stale, (old, old))

    found = status.collect(config)
    assert found.settle == "done"
    assert found.done == keys[:3] and found.capped == [keys[1]]
    assert found.running == [keys[3]]
    assert sorted(found.failed) == sorted([keys[4], keys[5]])
    assert found.todo == keys[6:]
    assert found.eta_s(jobs=2) == (len(keys[6:]) + 2 + 0.5) * 200.0 / 2
    assert found.stages["dataset"] == "missing"
    text = status.render(found, jobs=2)
    assert f"3 done, 1 running, 2 failed, {len(keys) - 6} to do (of {len(keys)}); 1 capped" in text


def test_independent_beds_are_counted_and_the_campaign_ends_at_its_models(tmp_path):
    config = load_config("config/reduced.yaml", {"results_dir": str(tmp_path / "results"),
                                                 "campaign": {"beds": "per_drop"}})
    results = tmp_path / "results"
    for bed_id in (0, 1, 2):
        _settled_bed(results / "beds" / f"bed_{bed_id:03d}")
    (results / "logs" / "beds" / "bed_003").mkdir(parents=True)
    (results / "logs" / "beds" / "bed_003" / "settle.log").write_text("LIGGGHTS ...")
    found = status.collect(config)
    assert found.settle == "8 beds: 3 done, 1 running, 4 to do"
    assert set(found.stages) == {"dataset", "models"}


def test_an_interrupted_drop_is_interrupted_at_once_not_running(tmp_path):
    config = load_config("config/reduced.yaml", {"results_dir": str(tmp_path / "results")})
    keys = list(campaign_table(config["campaign"])["density_key"])
    logs = tmp_path / "results" / "logs" / "drops"
    logs.mkdir(parents=True)
    (logs / f"rho_{keys[0]}.log").write_text("LIGGGHTS ...")  # fresh: would look running
    (logs / f"rho_{keys[0]}.runner.log").write_text(
        "2026-12-15 15:00:00 ERROR interrupted by SIGTERM after DROP_BLOCK 2 of 60 of deck.in.drop (...)\n")
    found = status.collect(config)
    assert found.interrupted == [keys[0]] and not found.running and not found.failed
    assert f"interrupted: {keys[0]}  (`make` runs them again)" in status.render(found, jobs=2)


def test_a_bed_whose_files_differ_from_its_record_is_damaged_not_done(tmp_path):
    config = load_config("config/reduced.yaml", {"results_dir": str(tmp_path / "results")})
    bed = tmp_path / "results" / "bed"
    _settled_bed(bed)
    (bed / "grains.csv").write_text("[]")
    settle = status.collect(config).settle
    assert settle.startswith(f"damaged ({bed / 'grains.csv'}: sha256 ") and settle.endswith("(same size))")
