"""The study's vocabulary, defined once and read by every stage after the simulation.

- units: SI inside the package; the display scales used on plots and in the report;
- the artifacts' columns, each with its unit and meaning;
- the features (FEATURES): the registry of the six kinematic features of the paper's Table 1,
  each with its column, symbol, TeX macro, definition, physical interpretation, display unit
  and how it is computed from the trajectory. A feature added here reaches the dataset, the
  models, the figures, the report's macros and the config schema's feature enum;
- the models: keys, display names, TeX macro names;
- readers of the dataset tables, so that every stage parses them the same way.

The simulation stage does not import this module, so that editing it never reruns a drop.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Protocol, Sequence

import numpy as np
import pandas as pd

# ------------------------------------------------------------------------------------- units

MM_PER_M = 1e3
MS_PER_S = 1e3
PERCENT = 1e2

# ----------------------------------------------------------------------------------- columns


@dataclass(frozen=True)
class Column:
    """One column of an artifact table: name (SI unit in the name), unit, meaning, and its type
    as a Table Schema names it (number, integer, boolean or string; the data package)."""

    name: str
    unit: str
    meaning: str
    type: str = "number"


DENSITY_COLUMN = "density_kg_m3"
LABEL_COLUMN = "penetration_depth_m"

TRAJECTORY_COLUMNS = (
    Column("step", "1", "LIGGGHTS time step of the row", "integer"),
    Column("time_s", "s", "time since the release of the intruder"),
    Column("x_m", "m", "horizontal position of the intruder's centre"),
    Column("y_m", "m", "height of the intruder's centre above the bottom wall"),
    Column("vx_m_s", "m/s", "horizontal velocity of the intruder"),
    Column("vy_m_s", "m/s", "vertical velocity of the intruder (negative: sinking)"),
    Column("omega_rad_s", "rad/s", "angular velocity of the intruder about z"),
)

DROP_COLUMNS = (
    Column("drop_id", "1", "index of the drop in the campaign table", "integer"),
    Column("density_key", "", "density with three decimals, the drop's folder name", "string"),
    Column(DENSITY_COLUMN, "kg/m^3", "intruder density (never shown to the models)"),
    Column("bed_id", "1", "bed the drop fell on (0: the shared bed)", "integer"),
    Column("bed_y_sup_m", "m", "surface height y_sup of that bed"),
    Column(LABEL_COLUMN, "m", "maximum penetration d_pen = y_sup - min y (the label)"),
    Column("time_of_max_penetration_s", "s", "time of the deepest point"),
    Column("stop_reason", "", "why the drop ended: slowed, or capped at the time limit", "string"),
    Column("blocks_run", "1", "blocks of the stop rule the drop ran", "integer"),
    Column("last_block_mean_speed_m_s", "m/s", "mean intruder speed in the last block"),
    Column("contact_time_geometric_s", "s", "first contact on the free-fall path, from the bed"),
    Column("contact_time_kinematic_s", "s", "first departure of y from free fall"),
    Column("wall_time_s", "s", "wall time of the drop's LIGGGHTS run"),
    Column("included", "", "whether the drop enters the models", "boolean"),
)

# A study's drops table (studies/<name>.yaml): the campaign's columns, then these, then one
# column level_<label> per factor (the factor's value for the drop, SI units).
STUDY_DROP_COLUMNS = (
    Column("study_key", "", "the drop's key in its study, its factor levels (e.g. gap_0.01__rho_27.125)", "string"),
    Column("release_x_offset_m", "m", "shift of the release point from the box centre (replicates)"),
    Column("release_gap_m", "m", "clearance of the intruder's lowest point above y_sup at release"),
    Column("impact_speed_m_s", "m/s", "free-fall speed at the geometric contact time, g t_c"),
    Column("window_shift_s", "s", "start of the reference-gap windows: when the intruder falls past the reference gap"),
    Column("floor_clearance_m", "m", "height of the intruder's lowest point above the bottom wall at its deepest"),
    Column("drop_folder", "", "the drop's folder under results_dir (the campaign's, or the shared store)", "string"),
    Column("bed_folder", "", "the folder of its bed under results_dir", "string"),
    Column("in_campaign", "", "whether the drop is one of the campaign's own drops", "boolean"),
    Column("twin_key", "", "the study key of this drop's twin (studies with twins; empty otherwise)", "string"),
    Column("twin_only", "", "whether the drop is in the study only as the twin of another", "boolean"),
)
LEVEL_PREFIX = "level_"


def level_column(label: str, key: str, values: Sequence) -> Column:
    """The drops table's column of one study factor (label, config key or density_kg_m3, levels)."""
    numeric = all(isinstance(value, (int, float)) and not isinstance(value, bool) for value in values)
    kind = "number" if numeric else "boolean" if all(isinstance(value, bool) for value in values) else "string"
    return Column(f"{LEVEL_PREFIX}{label}", unit_of_name(key) if numeric else "",
                  f"the drop's level of the study factor {label} ({key})", kind)


# The unit of a config key or column by the SI suffix of its name (longest suffix first);
# a name with none of them is dimensionless or a label.
UNIT_SUFFIXES = (("_kg_m3", "kg/m^3"), ("_m_s2", "m/s^2"), ("_m_s", "m/s"), ("_rad_s", "rad/s"),
                 ("_Pa", "Pa"), ("_J", "J"), ("_s", "s"), ("_m", "m"))


def unit_of_name(name: str) -> str:
    return next((unit for suffix, unit in UNIT_SUFFIXES if name.endswith(suffix)), "")


# features.csv: one row per drop and window, these columns first, then one per feature.
WINDOW_COLUMN = Column("window_s", "s", "end T of the early window [0, T] the row's features are taken over")
# Where a study's feature windows start (features.csv column window_origin). At the paper's gap
# both are the same windows; a higher drop reaches the bed later, so the windows from release
# would see only free fall.
WINDOW_ORIGINS = {
    "release": "t = 0 at the release, as in the paper",
    "reference_gap": "t = 0 when the intruder's lowest point falls past the reference gap (the paper's) above y_sup",
}
WINDOW_ORIGIN_COLUMN = Column("window_origin", "", "where a study's windows start: " + "; ".join(
    f"{key}: {meaning}" for key, meaning in WINDOW_ORIGINS.items()), "string")

# ----------------------------------------------------------------------------------- features


class WindowData(Protocol):
    """What a feature is computed from: the trajectory of one drop and one window [0, T].

    analysis/features.py provides it; times in s, values in SI units.
    """

    end_s: float                    # T
    early_s: tuple[float, float]    # the early sub-window [f0 T, f1 T]
    late_s: tuple[float, float]     # the late sub-window

    def value(self, column: str, t_s: float) -> float: ...      # the row at t, or interpolated
    def first(self, column: str) -> float: ...                  # the value at release
    def slope(self, column: str, t0_s: float, t1_s: float) -> float: ...  # least squares


@dataclass(frozen=True)
class WindowText:
    """Times of one window as the symbols (math) and definitions (text) print them."""

    window_s: float
    early_fraction: Sequence[float] = (0.6, 0.8)
    late_fraction: Sequence[float] = (0.8, 1.0)

    def ms(self, fraction: float = 1.0) -> str:
        """The time fraction * T in ms, as a number."""
        return f"{fraction * self.window_s * MS_PER_S:.4g}"

    def time(self, fraction: float = 1.0) -> str:
        """The time fraction * T in ms, as a subscript of a symbol."""
        return rf"{self.ms(fraction)}\,\mathrm{{ms}}"

    def span(self, fractions: Sequence[float]) -> str:
        """A sub-window as a subscript: '30-40 ms'."""
        return rf"{self.ms(fractions[0])}\mathrm{{-}}{self.ms(fractions[1])}\,\mathrm{{ms}}"

    @property
    def at(self) -> str:
        return self.time()

    @property
    def early(self) -> str:
        return self.span(self.early_fraction)

    @property
    def late(self) -> str:
        return self.span(self.late_fraction)

    def interval_ms(self, fractions: Sequence[float]) -> str:
        """A sub-window in a definition: '[30,40]'."""
        ms = self.window_s * MS_PER_S
        return f"[{fractions[0] * ms:g},{fractions[1] * ms:g}]"

    @property
    def t_ms(self) -> str:
        return f"{self.window_s * MS_PER_S:g}"


@dataclass(frozen=True)
class Feature:
    """One kinematic feature of the early window.

    column: features.csv column (SI unit in the name); macro: the report's TeX name
    (\\Feat<macro>, and the suffix of every per-feature macro); symbol(w) and definition(w):
    plain TeX math (no $) and TeX text for the window w (WindowText); interpretation: the
    paper's Table 1 "physical interpretation"; unit, scale: display unit and display = SI *
    scale; compute(w): the value from one drop's window (WindowData); si_unit and meaning: the
    features.csv column's unit and plain-text meaning, for any window (the data package).
    """

    column: str
    macro: str
    symbol: Callable[[WindowText], str]
    definition: Callable[[WindowText], str]
    interpretation: str
    unit: str
    scale: float
    compute: Callable[[WindowData], float]
    si_unit: str
    meaning: str
    paper: bool = False             # one of the paper's six (Table 1)

    @property
    def as_column(self) -> Column:
        return Column(self.column, self.si_unit, self.meaning)


# The paper's Table 1, in its order. FEATURES and FEATURE_COLUMNS are lists that stay the same
# objects: a consumer that imported them sees an entry registered later (register_feature).
FEATURES: list[Feature] = [
    Feature("y_m", "Y",
            symbol=lambda w: f"y_{{{w.at}}}",
            definition=lambda w: f"intruder height (centre) at $t={w.t_ms}$~ms",
            interpretation="how much it has sunk by $t = T_{\\mathrm{MAX}}$ (Fig.~\\ref{fig:schematic})",
            unit="mm", scale=MM_PER_M,
            compute=lambda d: d.value("y_m", d.end_s),
            si_unit="m", meaning="height of the intruder's centre above the bottom wall at t = window_s",
            paper=True),
    Feature("vy_m_s", "Vy",
            symbol=lambda w: f"v_{{y,{w.at}}}",
            definition=lambda w: f"vertical velocity at $t={w.t_ms}$~ms",
            interpretation="sinking speed at $t = T_{\\mathrm{MAX}}$",
            unit="m/s", scale=1.0,
            compute=lambda d: d.value("vy_m_s", d.end_s),
            si_unit="m/s", meaning="vertical velocity of the intruder at t = window_s (negative: sinking)",
            paper=True),
    Feature("vx_m_s", "Vx",
            symbol=lambda w: f"v_{{x,{w.at}}}",
            definition=lambda w: f"horizontal velocity at $t={w.t_ms}$~ms",
            interpretation="residual lateral drift",
            unit="mm/s", scale=MM_PER_M,
            compute=lambda d: d.value("vx_m_s", d.end_s),
            si_unit="m/s", meaning="horizontal velocity of the intruder at t = window_s",
            paper=True),
    Feature("dx_m", "Dx",
            symbol=lambda w: rf"\Delta x_{{{w.at}}}",
            definition=lambda w: f"$x({w.t_ms}\\,\\mathrm{{ms}})-x(0)$",
            interpretation="accumulated lateral displacement",
            unit="mm", scale=MM_PER_M,
            compute=lambda d: d.value("x_m", d.end_s) - d.first("x_m"),
            si_unit="m", meaning="horizontal displacement of the intruder from the release to t = window_s",
            paper=True),
    Feature("ay_early_m_s2", "AyEarly",
            symbol=lambda w: f"a_{{y,{w.early}}}",
            definition=lambda w: f"slope of $v_y$ in ${w.interval_ms(w.early_fraction)}$~ms",
            interpretation="bed slowing down shortly after contact",
            unit="m/s$^2$", scale=1.0,
            compute=lambda d: d.slope("vy_m_s", *d.early_s),
            si_unit="m/s^2", meaning="least-squares slope of vy over the early sub-window (by default [0.6, 0.8] window_s)",
            paper=True),
    Feature("ay_late_m_s2", "AyLate",
            symbol=lambda w: f"a_{{y,{w.late}}}",
            definition=lambda w: f"slope of $v_y$ in ${w.interval_ms(w.late_fraction)}$~ms",
            interpretation="slowing trend at the end of the window",
            unit="m/s$^2$", scale=1.0,
            compute=lambda d: d.slope("vy_m_s", *d.late_s),
            si_unit="m/s^2", meaning="least-squares slope of vy over the late sub-window (by default [0.8, 1.0] window_s)",
            paper=True),
]
FEATURE_COLUMNS: list[str] = [feature.column for feature in FEATURES]
# The paper's six, fixed: its numbers (correlations, subsets) are about these whatever is added.
PAPER_FEATURE_COLUMNS: tuple[str, ...] = tuple(feature.column for feature in FEATURES if feature.paper)


def register_feature(feature: Feature) -> None:
    """Add a feature to the registry (in place, so every stage that imported it sees it)."""
    if feature.column in FEATURE_COLUMNS or feature.macro in {f.macro for f in FEATURES}:
        raise ValueError(f"feature '{feature.column}' (macro {feature.macro}) is already registered")
    FEATURES.append(feature)
    FEATURE_COLUMNS.append(feature.column)


def unregister_feature(column: str) -> None:
    """Remove a feature registered by register_feature (tests add toy features this way)."""
    index = FEATURE_COLUMNS.index(column)
    del FEATURES[index]
    del FEATURE_COLUMNS[index]


def feature(column: str) -> Feature:
    """The registry entry of a features.csv column."""
    for entry in FEATURES:
        if entry.column == column:
            return entry
    raise KeyError(f"'{column}' is not a registered feature ({', '.join(FEATURE_COLUMNS)})")


def feature_macro(column: str) -> str:
    """The TeX name of a feature (\\Feat<macro>, and the suffix of its per-feature macros)."""
    return feature(column).macro


# ---------------------------------------------------------------------------------- display


@dataclass(frozen=True)
class Quantity:
    """How one SI column is shown: math symbol (no $), display unit, display = SI * scale."""

    symbol: str
    unit: str
    scale: float = 1.0

    @property
    def label(self) -> str:
        return f"${self.symbol}$ ({self.unit})" if self.unit else f"${self.symbol}$"


def feature_quantities(window_s: float = 0.05, early_fraction: Sequence[float] = (0.6, 0.8),
                       late_fraction: Sequence[float] = (0.8, 1.0)) -> dict[str, Quantity]:
    """Display of every registered feature of window T (the paper's symbols when T = 50 ms).

    The symbols are plain TeX math that both matplotlib's mathtext and LaTeX understand.
    """
    window = WindowText(window_s, early_fraction, late_fraction)
    return {feature.column: Quantity(feature.symbol(window), feature.unit, feature.scale)
            for feature in FEATURES}


LABEL_QUANTITY = Quantity(r"d_{\mathrm{pen}}", "mm", MM_PER_M)
DENSITY_QUANTITY = Quantity(r"\rho_{\mathrm{intr}}", "kg/m$^3$", 1.0)


# ------------------------------------------------------------------------------------- models


@dataclass(frozen=True)
class Model:
    """A regressor of the study: key (artifacts, config), display name, TeX macro prefix."""

    key: str
    name: str                       # on plots (Unicode)
    macro: str
    tex_name: str = ""              # in the report, where it differs from name

    @property
    def tex(self) -> str:
        return self.tex_name or self.name


# The paper's two models, the headline of every table.
MODELS = (Model("ridge", "Ridge", "Ridge"), Model("random_forest", "Random Forest", "Forest"))
MODEL_KEYS = tuple(model.key for model in MODELS)
MODEL_NAMES = {model.key: model.name for model in MODELS}
MODEL_MACROS = {model.key: model.macro for model in MODELS}
# Models beside the paper's two, in the same Pipeline and CV protocol (their grids: config
# models.<key>); the prediction-interval study compares them in a table of their own.
FURTHER_MODELS = (
    Model("hist_gradient_boosting", "Gradient boosting", "Boost"),
    Model("gaussian_process", "Gaussian process", "GP"),
    Model("k_nearest_neighbours", "k-nearest neighbours", "KNN", tex_name="$k$-nearest neighbours"),
)
FURTHER_MODEL_KEYS = tuple(model.key for model in FURTHER_MODELS)
ALL_MODEL_KEYS = (*MODEL_KEYS, *FURTHER_MODEL_KEYS)


def model(key: str) -> Model:
    """The vocabulary entry of a model key (the paper's two, then the further ones)."""
    for entry in (*MODELS, *FURTHER_MODELS):
        if entry.key == key:
            return entry
    raise KeyError(f"'{key}' is not a model of the study ({', '.join(ALL_MODEL_KEYS)})")


# The Katsuragi-Durian physics baseline (learning/katsuragi_durian.py), compared beside them.
PHYSICS_BASELINE = Model("kd", "Katsuragi–Durian", "KD", tex_name="Katsuragi--Durian")

# How a prediction interval is made (learning/prediction_intervals.py): key -> (name, meaning).
@dataclass(frozen=True)
class IntervalMethod:
    key: str
    name: str                       # on plots and in the report
    macro: str
    meaning: str


INTERVAL_METHODS = (
    IntervalMethod("split_conformal", "split conformal", "Split",
                   "the model fitted on part of the training drops, its residuals on the rest calibrate the interval"),
    IntervalMethod("cv_plus", "CV+", "CVPlus",
                   "cross-conformal (jackknife+ over K folds): every training drop calibrates, out of its fold"),
    IntervalMethod("native", "model's own", "Native",
                   "the quantile forest's weighted training labels, or the Gaussian process's posterior"),
)
INTERVAL_METHOD_KEYS = tuple(method.key for method in INTERVAL_METHODS)
# The models with an interval of their own (method "native").
NATIVE_INTERVAL_MODELS = ("random_forest", "gaussian_process")


@dataclass(frozen=True)
class DropSet:
    """A set of drops whose intervals are scored: key, name (report), what trains and what is predicted."""

    key: str
    name: str
    macro: str
    meaning: str


INTERVAL_SETS = (
    DropSet("test", "test drops", "Test", "the paper's test drops, the models trained on its training drops"),
    DropSet("kfold", "repeated K-fold", "Kfold", "every campaign drop out of fold, the folds reshuffled per repeat"),
    DropSet("independent_beds", "independent beds", "Beds",
            "drops on a bed of their own each, the models trained on the shared bed's training drops"),
    DropSet("extrapolation_within", "above the training densities", "Above",
            "campaign drops at or above the extrapolation threshold, trained below it"),
    DropSet("extrapolation_beyond", "beyond the campaign", "Beyond",
            "the extra drops outside the campaign's density range, trained below the threshold"),
)
INTERVAL_SET_KEYS = tuple(drop_set.key for drop_set in INTERVAL_SETS)

INTERVAL_COLUMNS = (
    Column("set", "", "the set of drops (INTERVAL_SETS)", "string"),
    Column("repeat", "1", "repeat of the K-fold (0 for the other sets)", "integer"),
    Column("drop_id", "1", "the drop's id in its dataset", "integer"),
    Column(DENSITY_COLUMN, "kg/m^3", "intruder density (never shown to the models)"),
    Column("model", "", "the model's key", "string"),
    Column("method", "", "how the interval is made (INTERVAL_METHODS)", "string"),
    Column("confidence", "1", "nominal coverage of the interval"),
    Column("real_m", "m", "the drop's maximum penetration d_pen"),
    Column("predicted_m", "m", "the model's point prediction of d_pen"),
    Column("lower_m", "m", "lower end of the interval"),
    Column("upper_m", "m", "upper end of the interval"),
    Column("covered", "", "whether real_m lies in [lower_m, upper_m]", "boolean"),
    Column("outside_training_range", "", "whether a feature of the drop lies outside its training drops' range", "boolean"),
)

# The paper's ±10 % band of relative error (Sec. 4.1, Fig. 6).
RELATIVE_ERROR_BAND = 0.10

# ------------------------------------------------------------------------------------ readers


def as_bool(column: pd.Series, name: str = "included") -> pd.Series:
    """A CSV column of booleans; one with missing values or odd spelling arrives as strings."""
    if column.dtype == bool:
        return column
    text = column.astype(str).str.strip().str.lower()
    unknown = sorted(set(text) - {"true", "false", "1", "0"})
    if unknown:
        raise ValueError(f"column '{name}' has values that are not booleans: {unknown}")
    return text.isin(["true", "1"])


def read_drops(path: str | Path) -> pd.DataFrame:
    """dataset/drops.csv (one row per drop, SI units); density_key kept as text ("27.100")."""
    drops = pd.read_csv(path, dtype={"density_key": str})
    drops["included"] = as_bool(drops["included"])
    return drops


def read_features(path: str | Path, window_s: float | None = None) -> pd.DataFrame:
    """dataset/features.csv (one row per drop and window); only window `window_s` if given."""
    features = pd.read_csv(path, dtype={"density_key": str})
    if window_s is None:
        return features
    if "window_s" in features:
        features = features[np.isclose(features["window_s"], window_s, rtol=0, atol=1e-9)]
    if features.empty:
        raise ValueError(f"{path} has no rows for window {window_s} s")
    return features


def feature_table(drops: pd.DataFrame, features: pd.DataFrame) -> pd.DataFrame:
    """One row per drop used by the models: features of one window, label and rho."""
    used = drops[drops["included"]]
    table = used.merge(features, on=["drop_id", "density_key"], how="inner", validate="1:1")
    return table.sort_values(DENSITY_COLUMN).reset_index(drop=True)
