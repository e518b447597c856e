"""Integrity records of settles and drops: written from the files, checked by every reader,
backfilled for results written before records existed (runtime.py, simulation/records.py,
operations/backfill.py)."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from penetration.analysis import trajectory
from penetration.operations import backfill
from penetration.runtime import (RECORD_NAME, SET_ASIDE_RECORD_NAME, IntegrityError, MalformedFileError, read_csv, read_json,
                                 record_differences, write_record)
from penetration.simulation import records

from adapter_calls import run_adapter

pytestmark = pytest.mark.unit

INTERVAL_S = 5e-4
GRAINS = 3


def settled_bed(folder: Path, grains: int = GRAINS) -> Path:
    folder.mkdir(parents=True)
    (folder / "bed.restart").write_bytes(b"LIGGGHTS restart")
    (folder / "grains.csv").write_text("id,x_m,y_m,radius_m\n" + "".join(f"{i},0.01,0.02,0.001\n" for i in range(1, grains + 1)))
    (folder / "bed.json").write_text(json.dumps({"y_sup_m": 0.1, "grain_count": grains, "box_x_m": 0.1, "box_y_m": 0.2}))
    return folder


def finished_drop(folder: Path, rows: int = 9, ran_s: float | None = None) -> Path:
    """A drop's five outputs in the deck's formats: `rows` trajectory rows one interval apart."""
    folder.mkdir(parents=True)
    lines = ["step time x y vx vy omega", "# Fix print output for fix trajectory"]
    lines += [f"{500 * i} {INTERVAL_S * i:.4f} 0.05 {0.1 - 1e-4 * i} 0 -0.01 0" for i in range(rows)]
    (folder / "trajectory.txt").write_text("\n".join(lines) + "\n")
    (folder / "blocks.txt").write_text("# TimeStep v_speed\n4000 0.0001\n")
    snapshot = "id,type,x_m,y_m,radius_m\n" + "".join(f"{i},1,0.01,0.02,0.001\n" for i in range(1, GRAINS + 1))
    for name in ("snapshot_050ms.csv", "snapshot_final.csv"):
        (folder / name).write_text(snapshot + f"{GRAINS + 1},2,0.05,0.09,0.01\n")
    ran_s = INTERVAL_S * (rows - 1) if ran_s is None else ran_s
    (folder / "stop.json").write_text(json.dumps({"physical_time_s": ran_s, "blocks_run": 1, "stop_reason": "slowed"}))
    return folder


def flip_one_byte(path: Path) -> None:
    """Change the last digit (or, in a file without digits, the last byte), keeping the size:
    only the digest can tell."""
    data = bytearray(path.read_bytes())
    i = max((i for i, b in enumerate(data) if chr(b) in "012345678"), default=len(data) - 1)
    data[i] = (data[i] + 1) % 256
    path.write_bytes(bytes(data))


def test_a_drop_record_lists_every_output_and_the_trajectory_extent(tmp_path):
    folder = finished_drop(tmp_path / "rho_20.000")
    record = records.write_drop_record(folder)
    assert sorted(record["files"]) == sorted(records.DROP_FILES)
    assert record["files"]["blocks.txt"]["size_bytes"] == (folder / "blocks.txt").stat().st_size
    assert (record["trajectory_rows"], record["trajectory_last_time_s"]) == (9, 0.004)
    assert json.loads((folder / RECORD_NAME).read_text()) == record
    assert record_differences(folder) == []
    assert records.record_state(folder, records.DROP_FILES) == ("matches", [])


@pytest.mark.parametrize("change, says", [
    (lambda p: flip_one_byte(p), "(same size)"),
    (lambda p: p.write_text(p.read_text()[:200]), "200 bytes, the record says"),
    (lambda p: p.unlink(), "missing"),
])
def test_every_change_to_a_recorded_output_is_named(tmp_path, change, says):
    folder = finished_drop(tmp_path / "rho_20.000")
    records.write_drop_record(folder)
    change(folder / "trajectory.txt")
    differences = record_differences(folder)
    assert len(differences) == 1 and differences[0].startswith(f"{folder / 'trajectory.txt'}: ")
    assert says in differences[0]
    assert records.record_state(folder, records.DROP_FILES) == ("differs", differences)


def test_the_readers_check_the_record_and_name_file_and_record(tmp_path):
    folder = finished_drop(tmp_path / "rho_20.000")
    records.write_drop_record(folder)
    assert read_json(folder / "stop.json")["blocks_run"] == 1
    assert len(read_csv(folder / "snapshot_final.csv")) == GRAINS + 1
    assert len(trajectory.read_raw(folder / "trajectory.txt", INTERVAL_S)) == 9
    for name, read in (("stop.json", read_json), ("snapshot_final.csv", read_csv),
                       ("trajectory.txt", lambda p: trajectory.read_raw(p, INTERVAL_S))):
        flip_one_byte(folder / name)
        with pytest.raises(IntegrityError) as raised:
            read(folder / name)
        assert str(raised.value).startswith(f"{folder / name}: differs from its integrity record {folder / RECORD_NAME}")
    # IntegrityError is a MalformedFileError, so every adapter reports it in one line.
    assert issubclass(IntegrityError, MalformedFileError)


def test_files_without_a_record_or_not_listed_in_it_are_read_unchecked(tmp_path):
    (tmp_path / "plain.json").write_text('{"a": 1}')
    assert read_json(tmp_path / "plain.json") == {"a": 1}
    write_record(tmp_path, ["plain.json"], {}, "test")
    (tmp_path / "other.json").write_text('{"b": 2}')
    assert read_json(tmp_path / "other.json") == {"b": 2}
    (tmp_path / "plain.json").write_text('{"a": 3}')
    with pytest.raises(IntegrityError, match="plain.json: differs"):
        read_json(tmp_path / "plain.json")


@pytest.mark.parametrize("record_text, says", [
    ('{"files": {"stop.json"', "not valid JSON"),
    ('{"files": {"stop.json": {"sha256": "ab"}}}', "not an integrity record"),
    ('[]', "not an integrity record"),
])
def test_a_damaged_record_is_itself_a_difference(tmp_path, record_text, says):
    folder = finished_drop(tmp_path / "rho_20.000")
    (folder / RECORD_NAME).write_text(record_text)
    differences = record_differences(folder)
    assert len(differences) == 1 and str(folder / RECORD_NAME) in differences[0] and says in differences[0]
    with pytest.raises(MalformedFileError, match=says):
        read_json(folder / "stop.json")


def test_a_drop_whose_trajectory_is_shorter_than_its_stop_record_gets_no_record(tmp_path):
    folder = finished_drop(tmp_path / "rho_20.000", rows=9, ran_s=0.2)
    with pytest.raises(MalformedFileError, match=r"trajectory.txt: ends at t = 0.004 s, but .*stop.json records a drop of 0.2 s"):
        records.write_drop_record(folder)
    assert not (folder / RECORD_NAME).exists()


def test_job_folder_states(tmp_path):
    assert records.record_state(tmp_path / "nothing", records.DROP_FILES) == ("none", [])
    folder = finished_drop(tmp_path / "rho_20.000")
    assert records.record_state(folder, records.DROP_FILES) == ("unrecorded", [])
    (folder / "stop.json").unlink()
    assert records.record_state(folder, records.DROP_FILES) == ("incomplete", [])


@pytest.mark.parametrize("damage, says", [
    (lambda f: (f / "bed.json").write_text((f / "bed.json").read_text()[:30]), "bed.json: not valid JSON (line 1 column"),
    (lambda f: (f / "bed.restart").unlink(), "bed.restart is missing"),
    (lambda f: (f / "bed.restart").write_bytes(b""), "bed.restart is empty"),
    (lambda f: (f / "grains.csv").write_text("id,x_m,y_m,radius_m\n1,0.01,0.02,0.001\n"), "grains.csv: 1 complete rows of the 3 grains"),
    (lambda f: (f / "grains.csv").write_text(""), "grains.csv: empty, no header"),
    (lambda f: (f / "bed.json").write_text('{"y_sup_m": "high"}'), "bed.json: no number for y_sup_m, grain_count"),
])
def test_a_damaged_unrecorded_bed_is_named_before_any_job(tmp_path, damage, says):
    folder = settled_bed(tmp_path / "bed")
    assert records.bed_damage(tmp_path / "not_settled_yet") is None
    assert "no integrity record" in records.bed_damage(folder)  # sound, but nothing vouches for it
    damage(folder)
    assert says in records.bed_damage(folder)


@pytest.mark.parametrize("name, change", [
    ("bed.restart", flip_one_byte), ("bed.restart", lambda p: p.write_bytes(b"")),
    ("grains.csv", flip_one_byte), ("bed.json", lambda p: p.unlink()),
])
def test_any_change_to_a_recorded_bed_is_named_before_any_job(tmp_path, name, change):
    folder = settled_bed(tmp_path / "bed")
    records.write_bed_record(folder)
    assert records.bed_damage(folder) is None
    change(folder / name)
    assert records.bed_damage(folder).startswith(f"{folder / name}: ")


def test_backfill_records_sound_unrecorded_jobs_and_nothing_else(tmp_path):
    results = tmp_path / "results"
    settled_bed(results / "bed")
    sound = finished_drop(results / "drops" / "rho_10.000")
    short = finished_drop(results / "drops" / "rho_20.000", ran_s=0.2)
    wrong_snapshot = finished_drop(results / "drops" / "rho_25.000")
    (wrong_snapshot / "snapshot_final.csv").write_text("id,type,x_m,y_m,radius_m\n1,1,0.01,0.02,0.001\n")
    recorded = finished_drop(results / "drops" / "rho_30.000")
    records.write_drop_record(recorded)
    flip_one_byte(recorded / "blocks.txt")
    unfinished = finished_drop(results / "drops" / "rho_40.000")
    (unfinished / "stop.json").unlink()

    report = backfill.record_finished_jobs(results, INTERVAL_S, GRAINS)
    assert report.recorded == [results / "bed", sound]
    assert set(report.refused) == {short, wrong_snapshot}
    assert "ends at t = 0.004 s" in report.refused[short]
    assert "snapshot_final.csv: 1 atoms, expected 3 grains and the intruder" in report.refused[wrong_snapshot]
    assert list(report.differing) == [recorded] and "blocks.txt" in report.differing[recorded]
    assert report.incomplete == [unfinished]
    assert (sound / RECORD_NAME).exists() and not (short / RECORD_NAME).exists()
    assert json.loads((sound / RECORD_NAME).read_text())["written_by"] == records.BY_TOOL
    assert record_differences(recorded), "a record that differs from its files was rewritten"
    assert report.lines()[0] == ("records: 2 written, 0 already there, 2 refused, 1 differ from their files, "
                                 "1 unfinished jobs left alone")

    again = backfill.record_finished_jobs(results, INTERVAL_S, GRAINS)
    assert again.recorded == [] and again.already == [results / "bed", sound]


def test_the_parse_adapter_refuses_a_changed_trajectory_in_one_line_and_writes_nothing(tmp_path, capsys):
    folder = finished_drop(tmp_path / "drops" / "rho_20.000")
    records.write_drop_record(folder)
    flip_one_byte(folder / "trajectory.txt")
    out = tmp_path / "trajectories" / "rho_20.000.csv.gz"
    with pytest.raises(SystemExit) as raised:
        run_adapter("parse_trajectory", input={"raw": folder / "trajectory.txt", "stop": folder / "stop.json"},
                    output={"trajectory": out}, params={"output_interval_s": INTERVAL_S},
                    log={"log": tmp_path / "parse.log"})
    assert raised.value.code == 1
    said = capsys.readouterr().err.strip().splitlines()
    assert len(said) == 1, said
    assert said[0].startswith(f"error: {folder / 'trajectory.txt'}: differs from its integrity record "
                              f"{folder / RECORD_NAME} (sha256 ")
    assert "(same size)" in said[0] and not out.exists()


def test_a_record_set_aside_by_a_plan_still_checks_the_files(tmp_path):
    folder = finished_drop(tmp_path / "drops" / "rho_20.000")
    records.write_drop_record(folder)
    (folder / RECORD_NAME).rename(folder / SET_ASIDE_RECORD_NAME)  # as rules/common.smk does
    assert records.record_state(folder, records.DROP_FILES) == ("matches", [])
    flip_one_byte(folder / "trajectory.txt")
    state, differences = records.record_state(folder, records.DROP_FILES)
    assert state == "differs" and differences[0].startswith(f"{folder / 'trajectory.txt'}: sha256 ")
    with pytest.raises(IntegrityError, match=f"differs from its integrity record {folder / SET_ASIDE_RECORD_NAME}"):
        trajectory.read_raw(folder / "trajectory.txt", INTERVAL_S)
    assert read_json(folder / "stop.json")["blocks_run"] == 1  # unchanged files still read
    report = backfill.record_finished_jobs(tmp_path, INTERVAL_S, GRAINS)
    assert list(report.differing) == [folder] and not report.recorded
    assert not (folder / RECORD_NAME).exists(), "the records tool blessed a drop found damaged"
