"""Rerun shipped drops and check that they are bit-identical (serial LIGGGHTS is deterministic).

`make verify` picks a few drops of the campaign at random, reruns each on the shipped bed into a
temporary folder with the same config, and compares the sha256 of every output file with the one
in the shipped drop's integrity record (so a shipped file changed since it was recorded cannot
vouch for itself); the stop record is compared field by field except the wall time.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from penetration.simulation import engines, identity, lammps, liggghts
from penetration.runtime import MalformedFileError, file_entry, read_json, read_record, record_differences

COMPARED_FILES = ("trajectory.txt", "blocks.txt", "snapshot_050ms.csv", "snapshot_final.csv")
# Measured, not simulated: they differ between runs of the same drop.
UNCOMPARED_STOP_FIELDS = {"wall_time_s", "cpu_time_s"}


def pick(keys: list[str], count: int, seed: int) -> list[str]:
    """`count` density keys drawn without replacement (all of them if count >= len(keys))."""
    rng = np.random.default_rng(seed)
    count = min(count, len(keys))
    return sorted(rng.choice(sorted(keys), size=count, replace=False).tolist())


def shipped_record(shipped: Path) -> dict:
    """The integrity record of a shipped drop; MalformedFileError if it has none or its files
    differ from it (checked before the rerun, which takes minutes)."""
    record = read_record(shipped)
    if record is None:
        raise MalformedFileError(f"{shipped}: no integrity record to verify against (`make records` writes it)")
    changed = record_differences(shipped)
    if changed:
        raise MalformedFileError(f"shipped drop changed since it was recorded: {'; '.join(changed)}")
    return record


def compare_drop(shipped: Path, rerun: Path) -> list[dict]:
    """One row per compared file: its sha256 in the shipped integrity record and in the rerun,
    identical or not; then the stop record, field by field.

    MalformedFileError if the shipped drop has no record or its files differ from it.
    """
    record = shipped_record(shipped)
    rows = []
    for name in COMPARED_FILES:
        recorded, rerun_sha = record["files"][name]["sha256"], file_entry(rerun / name)["sha256"]
        rows.append({"file": name, "shipped": recorded[:16], "rerun": rerun_sha[:16], "identical": recorded == rerun_sha})
    old, new = read_json(shipped / "stop.json"), read_json(rerun / "stop.json")
    # A field the shipped record lacks was added to the stop record after the campaign ran.
    differing = sorted(k for k in old if k not in UNCOMPARED_STOP_FIELDS and old[k] != new.get(k))
    rows.append({"file": "stop.json", "shipped": "", "rerun": "", "identical": not differing,
                 "differing_fields": differing, "new_fields": sorted(set(new) - set(old))})
    return rows


def rerun_drop(config: dict, results_dir: Path, key: str, workdir: Path, bed_folder: str = "bed",
               density_kg_m3: float | None = None) -> Path:
    """Rerun a drop on its shipped bed into workdir/rho_<key>/: the campaign's drop of density
    key `key`, or a study's drop of key `key` and its density. bed_folder: where the bed was
    settled (results_dir/bed_folder); the drop reads it as its engine does (engines.py)."""
    bed = Path(results_dir) / engines.drop_bed_folder(bed_folder, config)
    outputs = liggghts.drop_outputs(Path(workdir) / f"rho_{key}")
    density = float(key) if density_kg_m3 is None else density_kg_m3
    if engines.engine(config) == "lammps":
        lammps.drop(config, density, bed, outputs, Path(workdir) / "logs" / f"rho_{key}.log")
        return outputs["stop"].parent
    # A drop that shares its free fall resumes from the shipped one (its own files, recorded).
    fall = (bed / "free_falls" / identity.digest(identity.drop_settings(config))
            if liggghts.shared_free_fall(config) else None)
    liggghts.drop(config, density, bed / "bed.restart", bed / "grains.csv", read_json(bed / "bed.json"),
                  outputs, Path(workdir) / "logs" / f"rho_{key}.log", free_fall_folder=fall)
    return outputs["stop"].parent


def format_rows(key: str, rows: list[dict]) -> list[str]:
    lines = []
    for row in rows:
        verdict = "identical" if row["identical"] else "DIFFERENT"
        if row["shipped"]:
            detail = f"{row['shipped']} vs {row['rerun']}"
        else:
            detail = "fields " + (json.dumps(row["differing_fields"]) if row["differing_fields"] else "all equal")
            if row["new_fields"]:
                detail += f" (not in the shipped record: {', '.join(row['new_fields'])})"
        lines.append(f"rho_{key}  {row['file']:<20} {verdict:<10} {detail}")
    return lines
