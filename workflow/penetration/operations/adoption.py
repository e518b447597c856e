"""Adopt a campaign's finished drops and beds into the shared store, for a study that needs them.

A drop run by another campaign (e.g. the independent-bed campaign, config/independent_beds.yaml)
is the study's drop when it read the same settings: its bed's settle settings are the study
drop's bed settings, and its drop settings, with the bed's own seed in place of the campaign's
base seed, are the study drop's. Such a drop is linked (hard link, or a copy across file
systems) into results/store/drops/<name>/ with its integrity record, its bed into
results/store/beds/<digest>/, and their logs and benchmarks beside the store's; nothing is run
and nothing of the source is changed. A source whose files differ from their record is refused.
"""
from __future__ import annotations

import os
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from penetration.runtime import RECORD_NAME
from penetration.simulation import identity
from penetration.simulation.beds import assign_beds, bed_dir, settle_settings
from penetration.simulation.campaign import campaign_table
from penetration.simulation.records import BED_FILES, DROP_FILES, bed_damage, record_state
from penetration.study import PlannedDrop


@dataclass
class AdoptionReport:
    adopted: list[str] = field(default_factory=list)
    already: list[str] = field(default_factory=list)
    unmatched: list[str] = field(default_factory=list)  # study drops no source drop is
    refused: dict[str, str] = field(default_factory=dict)  # study drop -> why

    def lines(self) -> list[str]:
        said = [f"adopt: {len(self.adopted)} drops linked into the store, {len(self.already)} there already, "
                f"{len(self.unmatched)} not in the source campaign, {len(self.refused)} refused"]
        return said + [f"refused: {key}: {why}" for key, why in self.refused.items()]


@dataclass(frozen=True)
class SourceDrop:
    folder: Path  # the drop's folder
    bed_folder: Path
    results: Path
    relative: str  # drops/rho_<key>, for its logs and benchmark
    bed_relative: str


def source_drops(source_config: dict) -> dict[tuple, SourceDrop]:
    """The source campaign's drops by (density key, digest of bed settings, digest of drop settings)."""
    results = Path(source_config["results_dir"])
    table = assign_beds(campaign_table(source_config["campaign"]), source_config["campaign"]["beds"])
    count = int(table["bed_id"].max()) + 1
    drop_settings = identity.drop_settings(source_config)
    found = {}
    for row in table.itertuples():
        bed_settings = settle_settings(identity.settle_settings(source_config), int(row.bed_id), count)
        # The drop reads its bed through the restart: the bed's seed is the one it fell on.
        settings = identity.canonical({**drop_settings, "bed": {**drop_settings["bed"], "seed": bed_settings["bed"]["seed"]}})
        folder = bed_dir(int(row.bed_id), count)
        found[(row.density_key, identity.digest(bed_settings), identity.digest(settings))] = SourceDrop(
            results / "drops" / f"rho_{row.density_key}", results / folder, results,
            f"drops/rho_{row.density_key}", folder)
    return found


def _link_folder(source: Path, target: Path, names) -> None:
    """source/<names> into target/ at once: linked into a temporary folder, then renamed."""
    target.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
    try:
        for name in names:
            try:
                os.link(source / name, staging / name)
            except OSError:
                shutil.copy2(source / name, staging / name)
        os.rename(staging, target)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise


def _copy_beside(source: Path, target: Path) -> None:
    """A log or benchmark file of the adopted job, if it has one (provenance, not checked)."""
    if source.exists() and not target.exists():
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(source, target)


def adopt(planned: list[PlannedDrop], results_dir: str | Path, source_config: dict) -> AdoptionReport:
    results = Path(results_dir)
    sources = source_drops(source_config)
    report = AdoptionReport()
    for p in planned:
        if p.in_campaign:
            continue
        target = results / p.folder
        if (target / RECORD_NAME).exists():
            report.already.append(p.drop.key)
            continue
        match = sources.get((p.density_key, identity.digest(p.bed_settings), identity.digest(p.settings)))
        if match is None:
            report.unmatched.append(p.drop.key)
            continue
        state, differences = record_state(match.folder, DROP_FILES)
        damage = bed_damage(match.bed_folder)
        if state != "matches" or damage:
            report.refused[p.drop.key] = damage or "; ".join(differences) or f"{match.folder}: {state}"
            continue
        bed_target = results / p.settle_folder
        if not (bed_target / RECORD_NAME).exists():
            _link_folder(match.bed_folder, bed_target, [*BED_FILES, RECORD_NAME])
            for name in ("settle.log", "settle.runner.log"):
                _copy_beside(match.results / "logs" / match.bed_relative / name, results / "logs" / p.settle_folder / name)
            _copy_beside(match.results / "benchmarks" / match.bed_relative / "settle.tsv",
                         results / "benchmarks" / p.settle_folder / "settle.tsv")
        _link_folder(match.folder, target, [*DROP_FILES, RECORD_NAME])
        for suffix in (".log", ".runner.log"):
            _copy_beside(match.results / "logs" / f"{match.relative}{suffix}", results / "logs" / f"{p.folder}{suffix}")
        _copy_beside(match.results / "benchmarks" / f"{match.relative}.tsv", results / "benchmarks" / f"{p.folder}.tsv")
        report.adopted.append(p.drop.key)
    return report
