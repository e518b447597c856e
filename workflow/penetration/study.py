"""Studies: named sets of drops that differ in chosen config values (studies/<name>.yaml).

A study file declares its factors (a dotted config key, or the intruder density
density_kg_m3), the levels of each (a list, a linear or log range, seeded uniform draws), a
design (every combination, or a table of rows) and replicates (the release point shifted in x).
`load_study` validates the file against workflow/schemas/study.schema.yaml and every drop's
config against the config schema, naming the file and the key of any error; `study_drops`
expands it into one StudyDrop per drop, each with a readable key made of its factor values
(e.g. "gap_0.01__rho_27.125"), stable across runs and across growing the study, since a level
is written from its value alone. With `twins`, `study_twins` gives each drop's twin: the same
drop with the twinned factors at the base config's value.

`plan` says where each drop's files are: a drop whose settings and density are one of the
campaign's own drops is that drop (results/drops/rho_<key>/, never run twice); any other is
kept in the store, results/store/drops/rho_<key>__<digest>/, named by the digest of its
settings (simulation/identity.py), so every study that needs it reads the same folder and a
study that grows runs only its new drops. Beds likewise: the campaign's bed, or
results/store/beds/<digest>/ for a study whose factors change the settle (bed.settled_by
among them); a drop of one engine on a bed the other settled reads that bed brought into its
engine, the subfolder lammps/ or liggghts/ (rules import_bed, export_bed). A twin the study
needs only as a pair is planned too, marked twin_only.
"""
from __future__ import annotations

import copy
import functools
import itertools
import re
from dataclasses import dataclass, field, replace
from pathlib import Path

import jsonschema
import numpy as np
import yaml

from penetration.config import (ConfigError, config_value, load_schema, merge_into, read_config_file, validate,
                                workflow_config)
from penetration.simulation import engines, identity
from penetration.simulation.beds import SHARED_BED_DIR
from penetration.simulation.campaign import campaign_table, density_key

SCHEMA_PATH = Path(__file__).resolve().parents[1] / "schemas" / "study.schema.yaml"
STUDIES_DIR = Path(__file__).resolve().parents[2] / "studies"
# Relative to results_dir: each study's own tree, and the drops and beds studies share.
STUDY_TREE = "studies"
STORE_DROPS = "store/drops"
STORE_BEDS = "store/beds"

DENSITY_FACTOR = "density_kg_m3"
# The factor whose levels are the drop heights of the impact_scaling analysis.
HEIGHT_FACTOR = "drop.gap_m"
# The factors of the engine_comparison analysis: the engine of a drop (needed), of its bed.
ENGINE_FACTOR = "simulation.engine"
SETTLED_BY_FACTOR = "bed.settled_by"
# The config sections a drop's simulation reads: a factor is one of their keys.
FACTOR_SECTIONS = ("bed", "material", "simulation", "drop", "liggghts")
# The key of a table row's own release shifts (micrometres); no factor may take it as its label.
REPLICATE_LABEL = "dx"
# A drop's key: label_value parts joined by "__", then the replicate's shift if there are several.
# A value is a number or, for a key with named choices, a name (single underscores only).
_VALUE_PATTERN = r"(-?[0-9.e+-]+|[a-z][a-z0-9]*(_[a-z0-9]+)*)"
KEY_PATTERN = rf"[a-z][a-z0-9]*_{_VALUE_PATTERN}(__[a-z][a-z0-9]*_{_VALUE_PATTERN})*(__dx_-?[0-9.]+um)?"
# A level: a number, the name of one of a key's named choices (liggghts.hooke_constants), or
# true or false (drop.shared_free_fall).
Level = float | int | str | bool


@dataclass(frozen=True)
class StudyDrop:
    key: str
    levels: dict[str, Level]  # factor label -> value
    density_kg_m3: float
    overrides: dict = field(default_factory=dict)  # nested config overrides of this drop
    release_x_offset_m: float = 0.0


@dataclass(frozen=True)
class Study:
    name: str
    path: Path
    spec: dict
    config: dict  # config.yaml with the study's base, validated


@functools.lru_cache(maxsize=1)
def _integer_keys() -> frozenset[str]:
    """The dotted config keys of integer type (bed.seed, bed.grain_count, drop.max_blocks, ...)."""
    schema = load_schema()
    return frozenset(f"{section}.{key}" for section, sub in schema["properties"].items()
                     for key, spec in sub.get("properties", {}).items() if spec.get("type") == "integer")


def level_text(value: Level) -> str:
    """A level as it appears in keys: a name as it is, a number as the shortest repr that reads
    back as the value (0.01, 27.125)."""
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, str):
        return value
    text = repr(float(value))
    return text[:-2] if text.endswith(".0") else text


def factor_levels(factor: dict) -> list[Level]:
    """The levels of one factor, as declared (values, linear, log or random), each number
    rounded to 12 significant digits: the value simulated is the value its key shows (0.3, not
    0.30000000000000004). Names (the levels of a key with named choices) stay as they are."""
    if "values" in factor:
        levels = factor["values"]
        if all(isinstance(v, (str, bool)) for v in levels):
            return list(levels)
    elif "linear" in factor:
        r = factor["linear"]
        levels = np.linspace(r["start"], r["stop"], r["count"])
    elif "log" in factor:
        r = factor["log"]
        levels = np.geomspace(r["start"], r["stop"], r["count"])
    else:
        r = factor["random"]
        levels = np.random.default_rng(r["seed"]).uniform(r["low"], r["high"], r["count"])
    return [float(f"{float(v):.12g}") for v in levels]


def _named_choices(dotted: str, schema: dict) -> list[str] | None:
    """The names a config key takes (its schema enum), None for a key that is true or false,
    [] for a key that takes numbers."""
    section, _, key = dotted.partition(".")
    spec = schema["properties"].get(section, {}).get("properties", {}).get(key, {})
    return None if spec.get("type") == "boolean" else list(spec.get("enum", []))


def _as_level(value) -> Level:
    return value if isinstance(value, (str, bool)) else float(value)


def _config_key_exists(dotted: str, schema: dict) -> bool:
    section, _, key = dotted.partition(".")
    return key in schema["properties"].get(section, {}).get("properties", {})


def _nested(dotted: str, value) -> dict:
    section, _, key = dotted.partition(".")
    return {section: {key: value}}


def _check_spec(spec: dict, path: Path) -> None:
    """Schema and cross-field rules of a study file; ConfigError naming the file and the key."""
    schema = yaml.safe_load(SCHEMA_PATH.read_text())
    errors = sorted(jsonschema.Draft202012Validator(schema).iter_errors(spec), key=lambda e: list(map(str, e.absolute_path)))
    if errors:
        where = ".".join(map(str, errors[0].absolute_path)) or "(top level)"
        raise ConfigError(f"study file {path}: key '{where}': {errors[0].message}")
    config_schema = load_schema()
    labels = [factor["label"] for factor in spec["factors"]]
    if DENSITY_FACTOR not in [factor["key"] for factor in spec["factors"]]:
        raise ConfigError(f"study file {path}: key 'factors': a study needs the factor {DENSITY_FACTOR} "
                          f"(one level for a fixed density)")
    if len(set(labels)) != len(labels):
        raise ConfigError(f"study file {path}: key 'factors': labels {labels} repeat")
    if REPLICATE_LABEL in labels:
        raise ConfigError(f"study file {path}: key 'factors': the label '{REPLICATE_LABEL}' is the release shift's "
                          f"(replicates, or a table row's own shifts)")
    for i, factor in enumerate(spec["factors"]):
        if factor["key"] != DENSITY_FACTOR and not _config_key_exists(factor["key"], config_schema):
            raise ConfigError(f"study file {path}: key 'factors.{i}.key': '{factor['key']}' is neither "
                              f"{DENSITY_FACTOR} nor a key of the config schema")
        if factor["key"] != DENSITY_FACTOR and factor["key"].partition(".")[0] not in FACTOR_SECTIONS:
            raise ConfigError(f"study file {path}: key 'factors.{i}.key': '{factor['key']}' does not change a "
                              f"drop; a factor is a key of {', '.join(FACTOR_SECTIONS)} (others go in base)")
        if "log" in factor and min(factor["log"]["start"], factor["log"]["stop"]) <= 0:
            raise ConfigError(f"study file {path}: key 'factors.{i}.log': a log range needs start and stop > 0")
        kinds = set(map(type, factor_levels(factor)))
        named = _named_choices(factor["key"], config_schema)
        takes = f"one of {', '.join(named)}" if named else "true or false" if named is None else "numbers"
        wanted = {str} if named else {bool} if named is None else {float, int}
        if factor["key"] != DENSITY_FACTOR and not kinds <= wanted:
            raise ConfigError(f"study file {path}: key 'factors.{i}.values': '{factor['key']}' takes {takes}")
        if factor["key"] in _integer_keys() and any(v != int(v) for v in factor_levels(factor)):
            raise ConfigError(f"study file {path}: key 'factors.{i}': '{factor['key']}' takes whole numbers")
        levels = [level_text(v) for v in factor_levels(factor)]
        if len(set(levels)) != len(levels):
            raise ConfigError(f"study file {path}: key 'factors.{i}': factor '{factor['label']}' repeats a level")
    for j, label in enumerate(spec.get("twins", {}).get("factors", [])):
        if label not in labels:
            raise ConfigError(f"study file {path}: key 'twins.factors.{j}': '{label}' is not a factor label ({', '.join(labels)})")
        if next(f["key"] for f in spec["factors"] if f["label"] == label) == DENSITY_FACTOR:
            raise ConfigError(f"study file {path}: key 'twins.factors.{j}': a twin has its drop's density; "
                              f"'{label}' is the density factor")
    if "impact_scaling" in spec.get("analyses", []) and HEIGHT_FACTOR not in [f["key"] for f in spec["factors"]]:
        raise ConfigError(f"study file {path}: key 'analyses': impact_scaling needs a factor {HEIGHT_FACTOR}")
    if "engine_comparison" in spec.get("analyses", []) and ENGINE_FACTOR not in [f["key"] for f in spec["factors"]]:
        raise ConfigError(f"study file {path}: key 'analyses': engine_comparison needs a factor {ENGINE_FACTOR}")
    design = spec.get("design", {"kind": "full_factorial"})
    if design["kind"] == "table":
        for j, row in enumerate(design.get("rows") or []):
            if sorted(set(row) - {REPLICATE_LABEL}) != sorted(labels):
                raise ConfigError(f"study file {path}: key 'design.rows.{j}': labels {sorted(row)}, "
                                  f"expected {sorted(labels)} (and optionally {REPLICATE_LABEL})")
        if not design.get("rows"):
            raise ConfigError(f"study file {path}: key 'design.rows': a table design lists its rows")
    elif "rows" in design:
        raise ConfigError(f"study file {path}: key 'design.rows': only a table design has rows")


def load_study(path: str | Path, campaign_config: dict | None = None) -> Study:
    """A study file, checked: its schema, its factor keys, and the config of every one of its
    drops (so that a bad level is refused, naming its key, before any job).

    campaign_config: the validated config the study's base is merged onto (the workflow's
    config, e.g. with a reduced bed); config.yaml if None.
    """
    path = Path(path)
    if not re.fullmatch(r"[a-z][a-z0-9_]*", path.stem):
        raise ConfigError(f"study file {path}: its name must be lower-case letters, digits and _ (it names results/studies/<name>/)")
    spec = read_config_file(path)
    _check_spec(spec, path)
    spec = copy.deepcopy(spec)
    spec.setdefault("base", {})
    spec.setdefault("design", {"kind": "full_factorial"})
    spec.setdefault("replicates", {"release_x_offsets_um": [0]})
    spec.setdefault("analyses", [])
    try:
        if campaign_config is None:
            config = workflow_config(copy.deepcopy(spec["base"]))
        else:
            config = validate(_merged(campaign_config, spec["base"]))
    except ConfigError as error:
        raise ConfigError(f"study file {path}: base: {error}") from None
    study = Study(name=path.stem, path=path, spec=spec, config=config)
    for drop in study_drops(study):
        try:
            validate(_merged(config, drop.overrides))
        except ConfigError as error:
            raise ConfigError(f"study file {path}: drop {drop.key}: {error}") from None
    return study


def _merged(config: dict, overrides: dict) -> dict:
    merged = copy.deepcopy(config)
    merge_into(merged, copy.deepcopy(overrides))
    return merged


def _as_list(value) -> list:
    return list(value) if isinstance(value, (list, tuple)) else [value]


def _combinations(spec: dict) -> list[tuple[tuple, list]]:
    """(factor values, release shifts in um) of every combination the design drops."""
    factors = spec["factors"]
    shifts = spec["replicates"]["release_x_offsets_um"]
    if spec["design"]["kind"] != "table":
        return [(values, shifts) for values in itertools.product(*(factor_levels(f) for f in factors))]
    combinations = []
    for row in spec["design"]["rows"]:
        lists = [[_as_level(v) for v in _as_list(row[f["label"]])] for f in factors]
        row_shifts = _as_list(row.get(REPLICATE_LABEL, shifts))
        combinations += [(values, row_shifts) for values in itertools.product(*lists)]
    return combinations


def study_drops(study: Study) -> list[StudyDrop]:
    """Every drop of the study, in design order, then replicate order."""
    return [drop for drop, _ in _drops_and_twins(study)]


def study_twins(study: Study) -> dict[str, StudyDrop]:
    """Drop key -> its twin: the same drop with the factors of `twins.factors` at the study's
    base config value (e.g. the same density on the campaign's bed for a bed.seed factor).
    Empty for a study without twins."""
    return {drop.key: twin for drop, twin in _drops_and_twins(study) if twin is not None}


def _drops_and_twins(study: Study) -> list[tuple[StudyDrop, StudyDrop | None]]:
    spec, config = study.spec, study.config
    factors = spec["factors"]
    twinned = set(spec.get("twins", {}).get("factors", []))
    combinations = _combinations(spec)
    # Keys name the shift when any drop has a replicate, or when the shifts differ between rows.
    replicated = (any(len(shifts) > 1 for _, shifts in combinations)
                  or len({float(s) for _, shifts in combinations for s in shifts}) > 1)
    pairs = []
    for values, shifts in combinations:
        base = tuple(config_value(config, f["key"]) if f["label"] in twinned else v for f, v in zip(factors, values))
        for offset_um in shifts:
            drop = _drop(factors, values, float(offset_um), replicated, config)
            twin = _drop(factors, base, float(offset_um), replicated, config) if twinned else None
            pairs.append((drop, twin))
    drops = [drop for drop, _ in pairs]
    keys = [drop.key for drop in drops]
    repeated = sorted({key for key in keys if keys.count(key) > 1})
    if repeated:
        raise ConfigError(f"study file {study.path}: drops {repeated} appear twice")
    return pairs


def _drop(factors: list[dict], values: tuple, offset_um: float, replicated: bool, config: dict) -> StudyDrop:
    overrides: dict = {}
    density = None
    parts, levels = [], {}
    for factor, value in zip(factors, values):
        if factor["key"] == DENSITY_FACTOR:
            density = levels[factor["label"]] = float(density_key(value))  # simulated as its key says
            parts.append(f"{factor['label']}_{density_key(value)}")
        else:
            # An integer key (a seed, a count) gets an int: the config and the digest see 7, not 7.0.
            value = int(value) if factor["key"] in _integer_keys() else _as_level(value)
            levels[factor["label"]] = value
            merge_into(overrides, _nested(factor["key"], value))
            parts.append(f"{factor['label']}_{level_text(value)}")
    offset_m = offset_um * 1e-6
    # An unshifted drop keeps the config's release point, so that it is the same drop (same
    # digest) as the one another study or the campaign asks for without replicates.
    if offset_um:
        box_x = overrides.get("bed", {}).get("box_x_m", config["bed"]["box_x_m"])
        centre = config["drop"].get("intruder_x0_m")
        x0 = (box_x / 2 if centre is None else centre) + offset_m
        merge_into(overrides, {"drop": {"intruder_x0_m": x0}})
    if replicated:
        parts.append(f"dx_{level_text(offset_um)}um")
    key = "__".join(parts)
    if not re.fullmatch(KEY_PATTERN, key):
        raise ConfigError(f"drop key {key!r} is not of the form label_value__label_value")
    return StudyDrop(key=key, levels=levels, density_kg_m3=density, overrides=overrides, release_x_offset_m=offset_m)


def study_path(name: str) -> Path:
    """studies/<name>.yaml, or a study file elsewhere given by its path (ending in .yaml);
    ConfigError if there is no such study."""
    if name.endswith((".yaml", ".yml")):
        path = Path(name)
        if not path.is_file():
            raise ConfigError(f"study file {name}: not found")
        return path
    path = STUDIES_DIR / f"{name}.yaml"
    if not re.fullmatch(r"[a-z][a-z0-9_]*", name) or not path.exists():
        known = sorted(p.stem for p in STUDIES_DIR.glob("*.yaml"))
        raise ConfigError(f"no study '{name}' (studies/{name}.yaml); known: {', '.join(known) or 'none'}")
    return path


@dataclass(frozen=True)
class PlannedDrop:
    """A study drop and where its files are, relative to results_dir."""
    drop: StudyDrop
    density_key: str
    folder: str  # drops/rho_<key> (a campaign drop) or store/drops/rho_<key>__<digest>
    bed_folder: str  # the bed the drop reads: settle_folder, or its subfolder lammps/ or liggghts/ (engines.py)
    settle_folder: str  # where that bed was settled: the campaign's bed ("bed") or store/beds/<digest>
    settings: dict  # what the drop reads from the config (identity.drop_settings)
    bed_settings: dict  # what its bed's settle reads (identity.settle_settings)
    twin_key: str = ""  # the key of this drop's twin (study twins), if the study has twins
    twin_only: bool = False  # a twin the study needs only as the pair of one of its drops

    @property
    def in_campaign(self) -> bool:
        return not self.folder.startswith(STORE_DROPS)

    @property
    def trajectory(self) -> str:
        """The parsed trajectory, relative to results_dir."""
        name = Path(self.folder).name
        return f"trajectories/{name}.csv.gz" if self.in_campaign else f"store/trajectories/{name}.csv.gz"


def factor_label(study: Study, key: str) -> str:
    """The label of the study's factor on config key `key` (or density_kg_m3)."""
    return next(f["label"] for f in study.spec["factors"] if f["key"] == key)


def base_levels(study: Study) -> dict[str, Level]:
    """Factor label -> the base config's value of its key, the level other levels are compared
    with (the density has none; a null drop time step is the settle's)."""
    levels = {}
    for factor in study.spec["factors"]:
        if factor["key"] == DENSITY_FACTOR:
            continue
        value = config_value(study.config, factor["key"])
        if factor["key"] == "simulation.drop_timestep_s" and value is None:
            value = study.config["simulation"]["timestep_s"]
        if value is not None:
            levels[factor["label"]] = _as_level(value)
    return levels


def drop_config(study: Study, drop: StudyDrop) -> dict:
    """The validated config one drop of the study runs with. A drop time step equal to the
    settle's is written as null (the default, which means the same step), so that a study with a
    drop_timestep_s level at the settle's step shares its drops with every other study."""
    config = validate(_merged(study.config, drop.overrides))
    simulation = config["simulation"]
    if simulation.get("drop_timestep_s") == simulation["timestep_s"]:
        simulation["drop_timestep_s"] = None
    return config


def campaign_density_keys(config: dict) -> list[str]:
    """The density keys of the campaign's own drops: its table and the extra extrapolation drops
    (beyond.extrapolation.densities_kg_m3), which a study drop with the same settings reuses."""
    extra = [density_key(float(rho)) for rho in config["beyond"]["extrapolation"]["densities_kg_m3"]]
    return [*campaign_table(config["campaign"])["density_key"], *extra]


def plan(study: Study, campaign_config: dict, campaign_keys=None) -> list[PlannedDrop]:
    """Where every drop of the study is (see the module docstring).

    campaign_config: the workflow's config; campaign_keys: the density keys of its drops
    (default: campaign_density_keys(campaign_config)).
    """
    campaign_keys = set(campaign_density_keys(campaign_config) if campaign_keys is None else campaign_keys)
    shared_bed = campaign_config["campaign"].get("beds", "shared") == "shared"
    campaign_drop = identity.drop_settings(campaign_config)
    campaign_bed = identity.settle_settings(campaign_config)

    def place(drop: StudyDrop) -> PlannedDrop:
        config = drop_config(study, drop)
        settings, bed_settings = identity.drop_settings(config), identity.settle_settings(config)
        key = density_key(drop.density_kg_m3)
        on_campaign_bed = shared_bed and bed_settings == campaign_bed
        settle_folder = SHARED_BED_DIR if on_campaign_bed else f"{STORE_BEDS}/{identity.digest(bed_settings)}"
        # A LAMMPS drop on a LIGGGHTS bed reads that bed brought into LAMMPS (rule import_bed).
        bed_folder = engines.drop_bed_folder(settle_folder, config)
        if on_campaign_bed and settings == campaign_drop and key in campaign_keys:
            folder = f"drops/rho_{key}"
        else:
            # The bed's settings are part of the drop's (bed, material, simulation sections).
            folder = f"{STORE_DROPS}/rho_{key}__{identity.digest({'drop': settings, 'density_key': key})}"
        return PlannedDrop(drop, key, folder, bed_folder, settle_folder, settings, bed_settings)

    twins = study_twins(study)
    planned = [replace(place(drop), twin_key=twins[drop.key].key if drop.key in twins else "")
               for drop in study_drops(study)]
    own = {p.drop.key for p in planned}
    for twin in {t.key: t for t in twins.values()}.values():
        if twin.key not in own:
            planned.append(replace(place(twin), twin_only=True))
    return planned


def plan_table(planned: list[PlannedDrop]) -> list[dict]:
    """One row per drop: its key, its factor levels, its density and where its files are."""
    rows = []
    for index, p in enumerate(planned):
        rows.append({"drop_id": index, "study_key": p.drop.key, **{f"level_{label}": value for label, value in p.drop.levels.items()},
                     "density_key": p.density_key, "release_x_offset_m": p.drop.release_x_offset_m,
                     "drop_folder": p.folder, "bed_folder": p.bed_folder, "in_campaign": p.in_campaign,
                     "twin_key": p.twin_key, "twin_only": p.twin_only})
    return rows
