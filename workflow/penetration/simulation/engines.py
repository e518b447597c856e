"""Which DEM engine runs a drop and which settled the bed it falls on (simulation.engine,
bed.settled_by), and so which folder holds the bed the drop reads.

- liggghts drops on a LIGGGHTS bed: the bed's folder, as every drop before 2026-12-21.
- lammps drops on a LIGGGHTS bed: that bed brought into LAMMPS (lammps.import_bed, rule
  import_bed) in its subfolder `lammps/`; the LIGGGHTS bed itself is the one LIGGGHTS drops use,
  so the two engines' drops fall on the same grains.
- lammps drops on a LAMMPS bed (lammps.settle): the bed's folder; its settings differ from a
  LIGGGHTS bed's by bed.settled_by.
- liggghts drops on a LAMMPS bed: that bed brought into LIGGGHTS (lammps.export_bed, rule
  export_bed) in its subfolder `liggghts/`.
"""
from __future__ import annotations

from penetration.simulation.identity import ABSENT_MEANS

IMPORTED_BED_FOLDER = "lammps"  # a LIGGGHTS bed in LAMMPS
EXPORTED_BED_FOLDER = "liggghts"  # a LAMMPS bed in LIGGGHTS


def engine(config: dict) -> str:
    """simulation.engine: liggghts (absent) or lammps."""
    return config.get("simulation", {}).get("engine", ABSENT_MEANS["simulation.engine"])


def settled_by(config: dict) -> str:
    """bed.settled_by: liggghts (absent) or lammps."""
    return config.get("bed", {}).get("settled_by", ABSENT_MEANS["bed.settled_by"])


def imports_bed(config: dict) -> bool:
    """Whether the drops of this config fall on a LIGGGHTS bed brought into LAMMPS."""
    return engine(config) == "lammps" and settled_by(config) == "liggghts"


def exports_bed(config: dict) -> bool:
    """Whether the drops of this config fall on a LAMMPS bed brought into LIGGGHTS."""
    return engine(config) == "liggghts" and settled_by(config) == "lammps"


def drop_bed_folder(bed_folder: str, config: dict) -> str:
    """The folder (relative to results_dir) of the bed the drops of `config` read, for the bed
    settled in `bed_folder` ("bed", "beds/bed_003", "store/beds/<digest>")."""
    if imports_bed(config):
        return f"{bed_folder}/{IMPORTED_BED_FOLDER}"
    return f"{bed_folder}/{EXPORTED_BED_FOLDER}" if exports_bed(config) else bed_folder
