"""The dataset as a Frictionless Data Package: datapackage.json (specs.frictionlessdata.io).

Every table and every column is described from the vocabulary, never here: a column's type,
unit and meaning are its vocabulary.Column. The package carries the licence, the workflow's
version, the provenance (a hash of the config sections that make the data, the engine's version,
the beds' seeds) and each file's sha256 and size; `frictionless validate` checks the files
against those and every value against its column's type.

A table whose header differs from the vocabulary's columns is refused by name: the description
cannot drift from the data.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import pandas as pd

from penetration import vocabulary
from penetration.release import VERSION
from penetration.runtime import atomic_path, file_entry
from penetration.simulation.identity import sha256_of
from penetration.vocabulary import Column

PACKAGE_FILE = "datapackage.json"
LICENCE = {"name": "MIT", "path": "https://opensource.org/license/mit", "title": "MIT License"}
STUDY_SOURCE = {
    "title": "P. Altshuler, Prediction of the maximum penetration of a circular intruder in a "
             "two-dimensional granular bed from its early trajectory using Machine Learning "
             "(University of Havana)",
}


@dataclass(frozen=True)
class Table:
    """One CSV table of the package: resource name, path (relative to the package), columns."""

    name: str
    path: str
    title: str
    columns: tuple[Column, ...]
    primary_key: tuple[str, ...]


def _column(columns: Sequence[Column], name: str) -> Column:
    return next(column for column in columns if column.name == name)


def drops_columns(factors: Sequence[dict] = ()) -> tuple[Column, ...]:
    """dataset/drops.csv; with a study's factors (label, key, values), its study columns too."""
    if not factors:
        return vocabulary.DROP_COLUMNS
    levels = tuple(vocabulary.level_column(f["label"], f["key"], f["values"]) for f in factors)
    return (*vocabulary.DROP_COLUMNS, *vocabulary.STUDY_DROP_COLUMNS, *levels)


def features_columns(study: bool = False) -> tuple[Column, ...]:
    """dataset/features.csv: the drop's keys, the window (and a study's window origin), the features."""
    keys = tuple(_column(vocabulary.DROP_COLUMNS, name) for name in ("drop_id", "density_key"))
    window = (vocabulary.WINDOW_ORIGIN_COLUMN, vocabulary.WINDOW_COLUMN) if study else (vocabulary.WINDOW_COLUMN,)
    return (*keys, *window, *(feature.as_column for feature in vocabulary.FEATURES))


def dataset_tables(factors: Sequence[dict] = (), study: bool = False) -> list[Table]:
    features_key = ("drop_id", "window_origin", "window_s") if study else ("drop_id", "window_s")
    return [
        Table("drops", "dataset/drops.csv", "One row per drop: its density, label and stop (SI units)",
              drops_columns(factors), ("drop_id",)),
        Table("features", "dataset/features.csv", "One row per drop and early window: the kinematic features",
              features_columns(study), features_key),
    ]


def trajectory_table(density_key: str) -> Table:
    return Table(f"trajectory-rho-{density_key.replace('.', '-')}", f"trajectories/rho_{density_key}.csv.gz",
                 f"The intruder's trajectory of the drop at {density_key} kg/m^3, every output interval",
                 vocabulary.TRAJECTORY_COLUMNS, ("step",))


def field(column: Column) -> dict:
    described = {"name": column.name, "type": column.type, "description": column.meaning}
    if column.unit:
        described["unit"] = column.unit
    return described


def header(path: Path) -> list[str]:
    return list(pd.read_csv(path, nrows=0).columns)


def resource(root: Path, table: Table) -> dict:
    """The Tabular Data Resource of one table, after checking its header against the vocabulary."""
    path = root / table.path
    names = [column.name for column in table.columns]
    found = header(path)
    if found != names:
        missing = [name for name in names if name not in found]
        extra = [name for name in found if name not in names]
        raise ValueError(f"{path}: its columns are not the vocabulary's ({table.name}): "
                         f"missing {missing or 'none'}, not described {extra or 'none'}"
                         + ("" if missing or extra else ", order differs"))
    entry = file_entry(path)
    described = {
        "name": table.name,
        "path": table.path,
        "title": table.title,
        "profile": "tabular-data-resource",
        "format": "csv",
        "mediatype": "text/csv",
        "encoding": "utf-8",
        "bytes": entry["size_bytes"],
        "hash": f"sha256:{entry['sha256']}",
        "schema": {"fields": [field(column) for column in table.columns], "primaryKey": list(table.primary_key)},
    }
    if table.path.endswith(".gz"):
        described["compression"] = "gz"
    return described


def engine_versions(metadata: Sequence[dict]) -> list[str]:
    """Every engine version the beds' and drops' metadata name (keys ending in _version)."""
    return sorted({value for meta in metadata for key, value in meta.items() if key.endswith("_version")})


def package(root: str | Path, name: str, title: str, description: str, tables: Sequence[Table],
            settings: dict, bed_seeds: dict[str, int], metadata: Sequence[dict]) -> dict:
    """The data package over the tables under root (paths relative to root)."""
    root = Path(root)
    return {
        "profile": "tabular-data-package",
        "name": name,
        "title": title,
        "description": description,
        "version": VERSION,
        "licenses": [LICENCE],
        "sources": [STUDY_SOURCE],
        "keywords": ["granular matter", "discrete element method", "intruder penetration", "LIGGGHTS"],
        "resources": [resource(root, table) for table in tables],
        "provenance": {
            "workflow_version": VERSION,
            "config_sections": sorted(settings),
            "config_sha256": sha256_of(settings),
            "engine_versions": engine_versions(metadata),
            "bed_seeds": dict(sorted(bed_seeds.items())),
        },
    }


def write(path: str | Path, described: dict) -> None:
    """datapackage.json, keys in a fixed order and no timestamp: the same data, the same bytes."""
    with atomic_path(path) as out:
        Path(out).write_text(json.dumps(described, indent=2, ensure_ascii=False) + "\n")
