"""Integrity records for finished jobs that have none (`make records`).

Drops and beds written before the jobs wrote records have every output but no integrity.json;
the workflow refuses them while planning rather than trust or rerun them. This records their
files as they are, after the checks a consumer would make: the trajectory parses and runs as
long as its stop record says, the snapshots hold the bed plus the intruder, grains.csv holds
the grains bed.json counts. A folder whose record exists is never rewritten (a record that
differs from its files is damage to report, not to bless).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from penetration.analysis import trajectory
from penetration.runtime import MalformedFileError, read_csv, read_json
from penetration.simulation import records


@dataclass
class BackfillReport:
    recorded: list[Path] = field(default_factory=list)
    already: list[Path] = field(default_factory=list)
    refused: dict[Path, str] = field(default_factory=dict)  # folder -> why
    differing: dict[Path, str] = field(default_factory=dict)  # folder -> first difference
    incomplete: list[Path] = field(default_factory=list)

    def lines(self) -> list[str]:
        said = [f"records: {len(self.recorded)} written, {len(self.already)} already there, "
                f"{len(self.refused)} refused, {len(self.differing)} differ from their files, "
                f"{len(self.incomplete)} unfinished jobs left alone"]
        said += [f"refused: {folder}: {why}" for folder, why in self.refused.items()]
        said += [f"differs: {why} (not rewritten; rerun that job)" for why in self.differing.values()]
        return said


def job_folders(results_dir: str | Path) -> list[tuple[Path, tuple[str, ...]]]:
    """(folder, its job's output files) of every bed and drop under results_dir."""
    results = Path(results_dir)
    beds = [results / "bed", *sorted((results / "beds").glob("bed_*"))]
    drops = sorted((results / "drops").glob("rho_*"))
    return [(folder, records.BED_FILES) for folder in beds if folder.is_dir()] + \
           [(folder, records.DROP_FILES) for folder in drops if folder.is_dir()]


def check_drop_files(folder: Path, output_interval_s: float, grain_count: int) -> None:
    """What the drop's consumers will check, before its files are recorded (that the
    trajectory runs as long as the stop record says is checked by records.drop_facts)."""
    read_json(folder / "stop.json")
    trajectory.read_raw(folder / "trajectory.txt", output_interval_s)
    for name in ("snapshot_050ms.csv", "snapshot_final.csv"):
        snapshot = read_csv(folder / name)
        if len(snapshot) != grain_count + 1:
            raise MalformedFileError(f"{folder / name}: {len(snapshot)} atoms, expected {grain_count} grains "
                                     f"and the intruder")


def record_finished_jobs(results_dir: str | Path, output_interval_s: float, grain_count: int) -> BackfillReport:
    """Write the record of every finished job under results_dir that has none (config values:
    simulation.output_interval_s, bed.grain_count)."""
    report = BackfillReport()
    for folder, files in job_folders(results_dir):
        state, differences = records.record_state(folder, files)
        if state == "matches":
            report.already.append(folder)
        elif state == "differs":
            report.differing[folder] = differences[0]
        elif state == "incomplete":
            report.incomplete.append(folder)
        elif state == "unrecorded":
            try:
                if files == records.BED_FILES:
                    records.write_bed_record(folder, written_by=records.BY_TOOL)
                else:
                    check_drop_files(folder, output_interval_s, grain_count)
                    records.write_drop_record(folder, written_by=records.BY_TOOL)
            except MalformedFileError as error:
                report.refused[folder] = str(error)
                continue
            report.recorded.append(folder)
    return report
