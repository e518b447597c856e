"""Integrity records of the simulation jobs: what a finished settle or drop wrote, checked later.

The record format and the check of a file against it are in runtime.py (every reader uses
them). This module says what a drop's and a bed's record hold, checks that the files agree with
each other before it writes one (the trajectory runs as long as the stop record says, the grain
table has the grains bed.json counts), and says in what state a job's folder is.
"""
from __future__ import annotations

import math
from pathlib import Path

from penetration.runtime import (MalformedFileError, RECORD_NAME, read_csv, read_json, record_differences, record_path,
                                 write_record)

# A drop's output files by the keys liggghts.drop() takes (the drop rule names the same files).
DROP_OUTPUT_NAMES = {"trajectory": "trajectory.txt", "blocks": "blocks.txt", "snapshot_mid": "snapshot_050ms.csv",
                     "snapshot_final": "snapshot_final.csv", "stop": "stop.json"}
DROP_FILES = tuple(DROP_OUTPUT_NAMES.values())
BED_FILES = ("bed.restart", "grains.csv", "bed.json")
_BED_KEYS = ("y_sup_m", "grain_count", "box_x_m", "box_y_m")
_GRAIN_COLUMNS = ["id", "x_m", "y_m", "radius_m"]
# Who wrote a record: the job itself, or the records tool from files written before records existed.
BY_TOOL = "records tool, from the files on disk"


def trajectory_extent(path: str | Path) -> tuple[int, float]:
    """(rows, time of the last row in s) of the raw trajectory the drop deck writes."""
    rows, last_time_s = 0, math.nan
    header_seen = False
    for line in Path(path).read_text().splitlines():
        tokens = line.split()
        if not tokens or tokens[0].startswith("#"):
            continue
        if not header_seen:
            header_seen = True
            continue
        rows += 1
        try:
            last_time_s = float(tokens[1])
        except (IndexError, ValueError):
            raise MalformedFileError(f"{path}: trajectory row {rows} has no time value") from None
    return rows, last_time_s


def drop_facts(folder: str | Path) -> dict:
    """What a drop's record holds besides the files' digests; MalformedFileError naming the file
    if the outputs are incomplete or disagree with each other."""
    folder = Path(folder)
    for name in DROP_FILES:
        if not (folder / name).exists():
            raise MalformedFileError(f"{folder / name}: missing")
    stop = read_json(folder / "stop.json")
    rows, last_time_s = trajectory_extent(folder / "trajectory.txt")
    ran_s = stop.get("physical_time_s")
    if not isinstance(ran_s, (int, float)) or not math.isclose(last_time_s, ran_s, rel_tol=1e-9):
        raise MalformedFileError(f"{folder / 'trajectory.txt'}: ends at t = {last_time_s:.6g} s, but "
                                 f"{folder / 'stop.json'} records a drop of {ran_s} s")
    return {"trajectory_rows": rows, "trajectory_last_time_s": last_time_s}


def bed_facts(folder: str | Path) -> dict:
    """What a bed's record holds besides the files' digests; MalformedFileError naming the file
    if the bed is incomplete or its files disagree with each other."""
    folder = Path(folder)
    for name in BED_FILES:
        if not (folder / name).exists():
            raise MalformedFileError(f"{folder / name} is missing")
    meta = read_json(folder / "bed.json")
    lacking = [key for key in _BED_KEYS if not isinstance(meta.get(key), (int, float))]
    if lacking:
        raise MalformedFileError(f"{folder / 'bed.json'}: no number for {', '.join(lacking)}")
    grains = read_csv(folder / "grains.csv")
    if list(grains.columns) != _GRAIN_COLUMNS:
        raise MalformedFileError(f"{folder / 'grains.csv'}: columns {list(grains.columns)}, expected {_GRAIN_COLUMNS}")
    if len(grains) != meta["grain_count"] or grains.isna().any().any():
        raise MalformedFileError(f"{folder / 'grains.csv'}: {len(grains)} complete rows of the "
                                 f"{meta['grain_count']} grains that bed.json records")
    if (folder / "bed.restart").stat().st_size == 0:
        raise MalformedFileError(f"{folder / 'bed.restart'} is empty")
    return {"grain_count": int(meta["grain_count"])}


def write_drop_record(folder: str | Path, written_by: str = "drop job") -> dict:
    return write_record(folder, list(DROP_FILES), drop_facts(folder), written_by)


def write_bed_record(folder: str | Path, written_by: str = "settle job") -> dict:
    return write_record(folder, list(BED_FILES), bed_facts(folder), written_by)


def record_state(folder: str | Path, files: tuple[str, ...]) -> tuple[str, list[str]]:
    """(state, differences) of one job's folder. States:

    none        no output of the job there;
    incomplete  some outputs and no record: a job that did not finish (Snakemake reruns it);
    unrecorded  every output but no record: written before records existed, or the record
                was deleted; `make records` records the files if they agree with each other;
    matches     every file as recorded;
    differs     differences names each file that changed, is missing, or a damaged record.
    The record may be set aside (SET_ASIDE_RECORD_NAME) by a plan that found the files changed.
    """
    folder = Path(folder)
    if record_path(folder) is not None:
        differences = record_differences(folder)
        return ("differs" if differences else "matches"), differences
    present = sum((folder / name).exists() for name in files)
    return ("none" if not present else "unrecorded" if present == len(files) else "incomplete"), []


def bed_damage(folder: str | Path) -> str | None:
    """What is wrong with a settled bed, or None (as recorded, or not settled at all).

    Checked while Snakemake builds its plan: a damaged bed file would otherwise make Snakemake
    re-settle and, with the new bed, delete and rerun every finished drop on it.
    """
    folder = Path(folder)
    state, differences = record_state(folder, BED_FILES)
    if state == "differs":
        return "; ".join(differences)
    if state == "incomplete":
        missing = next(name for name in BED_FILES if not (folder / name).exists())
        return f"{folder / missing} is missing"
    if state == "unrecorded":
        try:
            bed_facts(folder)
        except MalformedFileError as error:
            return str(error)
        return (f"{folder}: no integrity record ({RECORD_NAME}); if these are the settle's own files, "
                f"`make records` records them")
    return None
