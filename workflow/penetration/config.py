"""Loading and checking the workflow configuration (config.yaml).

The JSON schema in workflow/schemas/config.schema.yaml checks types, ranges and key names;
`check_consistency` adds the rules that tie several keys together. Both run before any job, so
a bad value is reported with the key that holds it, never by a failed simulation.
"""
from __future__ import annotations

import copy
import functools
import math
from pathlib import Path
from typing import Any

import jsonschema
import yaml

from penetration.simulation.steps import ConfigError, drop_stage, step_counts, steps_of  # noqa: F401  (re-exported)
from penetration.simulation.beds import bed_count
from penetration.simulation.identity import ABSENT_MEANS
from penetration.learning import interval_sizes
from penetration.simulation.visual import every_steps
from penetration.vocabulary import FEATURE_COLUMNS

SCHEMA_PATH = Path(__file__).resolve().parent.parent / "schemas" / "config.schema.yaml"


def load_schema() -> dict:
    return copy.deepcopy(_parsed_schema())


@functools.lru_cache(maxsize=1)
def _parsed_schema() -> dict:
    # Parsed once per process: a study validates the config of each of its drops.
    with open(SCHEMA_PATH) as stream:
        return yaml.safe_load(stream)


def _fill_defaults(instance: Any, schema: dict) -> None:
    """Insert schema defaults for missing keys, recursively (objects only)."""
    if not isinstance(instance, dict) or schema.get("type") != "object":
        return
    for key, sub in schema.get("properties", {}).items():
        if key not in instance and "default" in sub:
            instance[key] = copy.deepcopy(sub["default"])
        if key in instance:
            _fill_defaults(instance[key], sub)


def _key_path(error: jsonschema.ValidationError) -> str:
    return ".".join(str(part) for part in error.absolute_path) or "(top level)"


def validate(config: dict) -> dict:
    """Return a copy of `config` with defaults filled, or raise ConfigError naming the key."""
    schema = load_schema()
    config = copy.deepcopy(config)
    _fill_defaults(config, schema)
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(config), key=lambda e: [str(p) for p in e.absolute_path])
    if errors:
        lines = []
        for error in errors:
            # The key's description says what the value means; a section's (an object's) would
            # only repeat what the section is for, so the missing or unknown key speaks alone.
            about = error.schema.get("description") if error.schema.get("type") != "object" else None
            hint = f" ({about})" if about else ""
            lines.append(f"config key '{_key_path(error)}': {error.message}{hint}")
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(lines))
    check_consistency(config)
    normalise_execution_keys(config)
    return config


def normalise_execution_keys(config: dict) -> None:
    """Drop, in place, the unused liggghts.mpirun of a serial run and every key of
    identity.ABSENT_MEANS that holds the value its absence means (liggghts.mpi_ranks 1,
    liggghts.hooke_constants per_contact, drop.shared_free_fall false).

    Written out or absent, such a key must give the same simulation params (Snakemake reruns a
    rule whose params changed) and digest, so the shipped drops stay current.
    """
    settings = config.get("liggghts", {})
    if settings.get("mpi_ranks", 1) == 1:
        settings.pop("mpirun", None)
    for dotted, value in ABSENT_MEANS.items():
        section, _, key = dotted.partition(".")
        if config.get(section, {}).get(key, value) == value:
            config.get(section, {}).pop(key, None)


def config_value(config: dict, dotted: str):
    """The value of a dotted key (section.key) of a validated config, also of a key that
    normalise_execution_keys left out because it held the value its absence means."""
    section, _, key = dotted.partition(".")
    if key not in config[section] and dotted in ABSENT_MEANS:
        return ABSENT_MEANS[dotted]
    return config[section][key]


def read_config_file(path: str | Path) -> dict:
    """A YAML config file as a dict; ConfigError (one line, naming the file) if it cannot be read."""
    try:
        with open(path) as stream:
            config = yaml.safe_load(stream) or {}
    except OSError as error:
        raise ConfigError(f"config file {path}: {error.strerror or error}") from None
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        where = f" line {mark.line + 1}" if mark is not None else ""
        raise ConfigError(f"config file {path}:{where}: not valid YAML ({getattr(error, 'problem', None) or error})") from None
    if not isinstance(config, dict):
        raise ConfigError(f"config file {path}: a mapping of sections expected, not {type(config).__name__}")
    return config


def load_config(path: str | Path, overrides: dict | None = None) -> dict:
    """Read a YAML config file, apply nested `overrides`, validate and fill defaults."""
    config = read_config_file(path)
    if overrides:
        merge_into(config, overrides)
    return validate(config)


def load_workflow_config(path: str | Path, overrides: dict | None = None) -> dict:
    """The config Snakemake runs with `--configfile path`: config.yaml (beside the Snakefile)
    with `path` merged on top, then the nested `overrides`, validated. An overlay such as
    config/independent_beds.yaml is not a config on its own, and a full config that leaves a
    key out (config/big.yaml) takes config.yaml's value, not the schema's default: every tool
    that takes --configfile loads it this way, so that it sees the drops Snakemake runs."""
    config = read_config_file(path)
    if overrides:
        merge_into(config, overrides)
    return workflow_config(config)


def workflow_config(overrides: dict) -> dict:
    """config.yaml (beside the Snakefile) with the nested `overrides` merged on top, validated."""
    return load_config(Path(__file__).resolve().parents[2] / "config.yaml", overrides)


def merge_into(base: dict, extra: dict) -> None:
    """Merge the nested dict `extra` into `base`, in place: a value of extra replaces base's,
    a section is merged key by key."""
    for key, value in extra.items():
        if isinstance(value, dict) and isinstance(base.get(key), dict):
            merge_into(base[key], value)
        else:
            base[key] = value


def rayleigh_time_s(config: dict) -> float:
    """Rayleigh time of the smallest grain, s: pi r sqrt(rho / G) / (0.1631 nu + 0.8766), with
    G = Y / (2 (1 + nu)); the estimate fix check/timestep/gran prints (LIGGGHTS documentation)."""
    from penetration.simulation.liggghts import size_class_radii  # the radii the settle deck inserts

    bed, mat = config["bed"], config["material"]
    radius = float(min(size_class_radii(bed)))
    nu = mat["poisson_ratio"]
    shear_modulus = mat["youngs_modulus_Pa"] / (2 * (1 + nu))
    return math.pi * radius * math.sqrt(bed["grain_density_kg_m3"] / shear_modulus) / (0.1631 * nu + 0.8766)


def _require(condition: bool, message: str) -> None:
    if not condition:
        raise ConfigError(message)


# The densest random packing that sequential insertion of discs reaches (random sequential
# adsorption, jamming coverage 0.547): insert/pack cannot place more grains in its region.
INSERTION_COVERAGE_LIMIT = 0.547


def _non_finite_keys(value: Any, key: str = "") -> list[str]:
    """Dotted keys of every NaN or infinite number in a nested config."""
    if isinstance(value, dict):
        return [bad for name, item in value.items() for bad in _non_finite_keys(item, f"{key}.{name}" if key else str(name))]
    if isinstance(value, list):
        return [bad for i, item in enumerate(value) for bad in _non_finite_keys(item, f"{key}[{i}]")]
    if isinstance(value, float) and not math.isfinite(value):
        return [key]
    return []


def _check_insertion(bed: dict) -> None:
    """The settle's insertion region (liggghts.insertion_region) must hold a grain and then all
    of them."""
    from penetration.simulation.liggghts import insertion_region, size_class_radii

    radii = size_class_radii(bed)
    r_max = float(radii.max())
    region = insertion_region(bed)
    width = region["insert_xhi"] - region["insert_xlo"]
    height = region["insert_yhi"] - region["insert_ylo"]
    _require(height >= 2 * r_max and width >= 2 * r_max,
             f"config keys 'bed.insert_height_m' ({bed['insert_height_m']} m) and 'bed.box_x_m' "
             f"({bed['box_x_m']} m): the insertion region must be at least one largest grain "
             f"diameter ({2 * r_max:.4g} m) wide and tall above the bottom wall")
    grain_area = math.pi * float((radii**2).mean())
    most = int(INSERTION_COVERAGE_LIMIT * width * height / grain_area)
    _require(bed["grain_count"] <= most,
             f"config key 'bed.grain_count' = {bed['grain_count']}: the insertion region "
             f"({width:.4g} x {height:.4g} m, set by 'bed.box_x_m' and 'bed.insert_height_m') holds "
             f"at most {most} grains of this size (random insertion covers {INSERTION_COVERAGE_LIMIT:.1%})")


def check_consistency(config: dict) -> None:
    """Rules that involve several keys. Raises ConfigError naming the keys."""
    non_finite = _non_finite_keys(config)
    if non_finite:
        raise ConfigError(f"config key '{non_finite[0]}' is not a finite number")
    bed, drop, camp, feat, sim = (config[k] for k in ("bed", "drop", "campaign", "features", "simulation"))
    step_counts(config)  # every settle duration a whole number of settle steps
    _check_insertion(bed)
    # The mid-drop snapshot is written during the first block, the shortest run a drop makes.
    _require(drop["snapshot_time_s"] <= drop["block_time_s"],
             f"config keys 'drop.snapshot_time_s' ({drop['snapshot_time_s']} s) and 'drop.block_time_s' "
             f"({drop['block_time_s']} s): the snapshot must fall within the first block, which every drop runs")
    # The features a subset may name are the registry's, so that a feature added there needs
    # no edit of the schema.
    for name, columns in config.get("models", {}).get("subsets", {}).items():
        unknown = [column for column in columns if column not in FEATURE_COLUMNS]
        _require(not unknown, f"config key 'models.subsets.{name}': {unknown} are not features "
                              f"(registered: {', '.join(FEATURE_COLUMNS)})")
    # The LAMMPS drops (simulation.engine) run on one rank, each with its own fall, on a bed
    # LIGGGHTS settled and LAMMPS took over, or LAMMPS settled itself.
    if config_value(config, "simulation.engine") == "lammps":
        _require(not drop.get("shared_free_fall"),
                 "config keys 'simulation.engine' (lammps) and 'drop.shared_free_fall': a LAMMPS drop falls on its own; "
                 "set drop.shared_free_fall: false")
        _require(config_value(config, "liggghts.mpi_ranks") == 1,
                 "config keys 'simulation.engine' (lammps) and 'liggghts.mpi_ranks': LAMMPS drops run on one rank")
    # A drop resumed from the shared free fall ends its first block without the stop test.
    _require(not drop.get("shared_free_fall") or drop["max_blocks"] >= 2,
             f"config keys 'drop.shared_free_fall' and 'drop.max_blocks' ({drop['max_blocks']}): a shared free fall "
             f"needs at least 2 blocks")
    counts = step_counts(drop_stage(config))
    # The visual dump's intervals (make movie, the force network) are whole numbers of drop steps.
    visual = config.get("visual", {})
    for key in ("interval_s", "network_interval_s"):
        if key in visual:
            every_steps(config, visual[key], f"visual.{key}")
    start, end = visual.get("time_span_s", [0, None])
    _require(start is None or end is None or start < end,
             f"config key 'visual.time_span_s' = {[start, end]}: the start must come before the end")
    _require(counts["block_steps"] % counts["output_steps"] == 0,
             "config key 'drop.block_time_s' must be a whole number of 'simulation.output_interval_s'")
    _require(counts["snapshot_steps"] % counts["output_steps"] == 0,
             "config key 'drop.snapshot_time_s' must be a whole number of 'simulation.output_interval_s'")
    _require(camp["density_min_kg_m3"] < camp["density_max_kg_m3"],
             f"config keys 'campaign.density_min_kg_m3' ({camp['density_min_kg_m3']}) must be "
             f"smaller than 'campaign.density_max_kg_m3' ({camp['density_max_kg_m3']})")
    _require(bed["insert_height_m"] <= bed["box_y_m"],
             "config key 'bed.insert_height_m' must not exceed 'bed.box_y_m'")
    _require(bed["ke_threshold_rest_J"] <= bed["ke_threshold_paper_J"],
             "config key 'bed.ke_threshold_rest_J' must not exceed 'bed.ke_threshold_paper_J'")
    _require(2 * drop["intruder_radius_m"] < bed["box_x_m"],
             "config key 'drop.intruder_radius_m': the intruder must fit between the walls (2R < bed.box_x_m)")
    x0 = drop.get("intruder_x0_m")
    if x0 is not None:
        _require(drop["intruder_radius_m"] < x0 < bed["box_x_m"] - drop["intruder_radius_m"],
                 "config key 'drop.intruder_x0_m' must keep the intruder inside the box")
    limit = sim["timestep_limit_rayleigh_fraction"]
    for key, dt in (("simulation.timestep_s", sim["timestep_s"]), ("simulation.drop_timestep_s", sim.get("drop_timestep_s"))):
        if dt is None:
            continue
        fraction = dt / rayleigh_time_s(config)
        _require(fraction <= limit,
                 f"config key '{key}' = {dt} s is {100 * fraction:.1f} % of the Rayleigh time of the smallest "
                 f"grain ({rayleigh_time_s(config):.3e} s); 'simulation.timestep_limit_rayleigh_fraction' allows "
                 f"at most {100 * limit:.0f} % (results/ensembles/timestep holds the convergence study)")
    max_drop_time = drop["max_blocks"] * drop["block_time_s"]
    windows = list(feat["windows_s"]) + [feat["main_window_s"]]
    for key, frac in (("early_subwindow_fraction", feat["early_subwindow_fraction"]),
                      ("late_subwindow_fraction", feat["late_subwindow_fraction"])):
        _require(frac[0] < frac[1],
                 f"config key 'features.{key}' = {frac}: the start must be smaller than the end "
                 "(fractions of T_MAX in [0, 1])")
    for window in windows:
        _require(window <= max_drop_time,
                 f"config key 'features.windows_s' / 'features.main_window_s': T_MAX = {window} s is "
                 f"longer than a drop can run (drop.max_blocks * drop.block_time_s = {max_drop_time} s)")
        for key in ("early_subwindow_fraction", "late_subwindow_fraction"):
            lo, hi = feat[key]
            rows = (hi - lo) * window / sim["output_interval_s"]
            _require(rows >= 2 - 1e-9,
                     f"config key 'features.{key}': at T_MAX = {window} s the sub-window spans fewer "
                     "than 3 trajectory rows; a slope needs more (widen it or lower simulation.output_interval_s)")
    ms_labels = [round(w * 1000) for w in windows]
    for window, label in zip(windows, ms_labels):
        _require(math.isclose(window * 1000, label, abs_tol=1e-6),
                 f"config key 'features.windows_s': {window} s is not a whole number of milliseconds")
    models = config["models"]
    n_drops = camp["size"] + len(camp.get("extra_densities_kg_m3", []))
    n_test = math.ceil(models["test_fraction"] * n_drops)
    # A validation fold of one drop has no R^2: the grid search would pick its first point.
    _require(n_drops - n_test >= 2 * models["cv_folds"],
             f"config keys 'campaign.size' ({camp['size']}) and 'models.cv_folds' ({models['cv_folds']}): "
             f"{n_drops - n_test} training drops cannot fill {models['cv_folds']} folds of at least 2 drops")
    try:
        n_beds = bed_count(camp.get("beds", "shared"), n_drops)
    except ValueError as error:
        raise ConfigError(str(error)) from None
    # The prediction intervals of the paper's split, in the report of a campaign on one bed (the
    # resampled sets, smaller, are left out where too small, and the report says so).
    intervals = config.get("prediction_intervals", {})
    if intervals and n_beds == 1:
        shortfall = interval_sizes.shortfall(intervals["confidence_levels"], intervals["calibration_fraction"],
                                       intervals["cv_plus_folds"], n_drops - n_test)
        _require(shortfall is None, f"{shortfall} (the paper's split, campaign.size {camp['size']})")
    if 1 < n_beds < n_drops:  # beds shared by several drops: the models split by bed
        n_test_beds = math.ceil(models["test_fraction"] * n_beds)
        _require(n_beds - n_test_beds >= models["cv_folds"],
                 f"config keys 'campaign.beds' ({n_beds}) and 'models.cv_folds' ({models['cv_folds']}): "
                 f"the models split by bed, and {n_beds - n_test_beds} training beds cannot fill "
                 f"{models['cv_folds']} folds")
