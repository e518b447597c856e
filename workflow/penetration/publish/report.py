"""The generated TeX inputs of the report: numbers, decisions and tables.

- numbers.tex: one \\newcommand per number the report quotes (reproduction and paper), and
  the decisions of the "what differs" paragraph as \\newif flags (difference_decisions:
  which model wins, whether contact time, label range, subsets and the window sweep agree
  with the paper);
- table_metrics.tex: the paper's Table 2 layout (best hyperparameters, CV R^2, test metrics);
- table_features.tex: the paper's Table 1 (definitions of the six features) plus their range;
- table_comparison.tex: this reproduction beside the paper, quantity by quantity.

The sentences live in report/report.tex and report/sections/*.tex (here: differences.tex),
which branch on the flags; Python writes numbers, labels and tables, no prose. Reproduced
numbers are always read from the artifacts of the earlier stages or from the configuration;
the paper's numbers live only in PAPER below. Captions and floats belong to report/report.tex.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np
import pandas as pd

from penetration.runtime import atomic_path, read_json
from penetration.simulation.campaign import pick_density_key
from penetration.simulation.identity import ABSENT_MEANS
from penetration.vocabulary import (DENSITY_COLUMN, FEATURE_COLUMNS, LABEL_COLUMN, MM_PER_M, MODEL_KEYS,
                                    MODEL_MACROS, MODEL_NAMES, MS_PER_S, PAPER_FEATURE_COLUMNS,
                                    RELATIVE_ERROR_BAND, WindowText, feature, feature_macro,
                                    feature_quantities, feature_table, read_drops, read_features)

# The paper's numbers (Altshuler, "Prediction of the maximum penetration of a circular intruder
# in a two-dimensional granular bed from its early trajectory using Machine Learning"), SI units,
# each with the section of the paper that states it.
PAPER = {
    # Sec. 2 "Description of the data", stages 1-3.
    "grain_count": 2700,
    "box_x_m": 0.10,
    "box_y_m": 0.23,
    "y_sup_m": 0.105388,
    "intruder_y0_m": 0.116388,
    "intruder_radius_m": 0.01,
    "n_drops": 100,
    "density_range_kg_m3": (10.0, 45.0),
    # Sec. 3.1 and Supplementary b): geometric contact time over the 100 drops.
    "contact_time_mean_s": 26.16e-3,
    "contact_time_std_s": 0.43e-3,
    "contact_time_min_s": 23.88e-3,
    "contact_time_max_s": 27.36e-3,
    "post_impact_min_s": 22.6e-3,
    # Sec. 3.2: Pearson r of each feature with the label.
    "correlation_with_label": {
        "y_m": -0.949, "ay_early_m_s2": -0.948, "vy_m_s": -0.940,
        "ay_late_m_s2": -0.815, "dx_m": -0.809, "vx_m_s": -0.530,
    },
    "collinearity_max_r": 0.99,
    # Sec. 3.3: 80/20 split, seed 12345; Sec. 3.4 and Table 2: 5-fold CV.
    "n_train": 80,
    "n_test": 20,
    "cv_folds": 5,
    # Sec. 4.1, Table 2; the forest's train R^2 is in the caption of Fig. 5.
    "models": {
        "ridge": {"best_params": {"alpha": 0.01}, "cv_r2_mean": 0.903, "test_r2": 0.899,
                  "test_mae_m": 4.06e-3, "test_rmse_m": 4.38e-3},
        "random_forest": {"best_params": {"n_estimators": 300, "max_depth": 5,
                                          "min_samples_leaf": 2},
                          "cv_r2_mean": 0.973, "train_r2": 0.994, "test_r2": 0.951,
                          "test_mae_m": 2.32e-3, "test_rmse_m": 3.05e-3},
    },
    # Sec. 4.1, Fig. 6: Random Forest, 14 of 20 test drops within +-10 %.
    "forest_within_10pct_fraction": 0.70,
    "forest_within_10pct_count": 14,
    # Sec. 4.1 "Which feature should be used?": same split and hyperparameters (test R^2).
    "subsets": [
        {"features": ["y_m"], "ridge": 0.894, "random_forest": 0.958},
        {"features": ["y_m", "ay_early_m_s2", "vy_m_s"], "ridge": 0.895, "random_forest": 0.954},
        {"features": list(PAPER_FEATURE_COLUMNS), "ridge": 0.899, "random_forest": 0.951},
    ],
    "subset_importance_share": 0.994,  # {y, ay_early, vy}: share of RF importance
    # Supplementary a), Fig. 7: label between ~10 and ~55 mm (two groups, 10-30 and 50-55 mm).
    "label_range_m": (0.010, 0.055),
    # Supplementary b), Fig. 8: test R^2 by window; only 20 and 50 ms are given as numbers,
    # and "0.87-0.98 for all T_MAX >= 25 ms".
    "sweep_test_r2": {0.020: {"ridge": -0.009, "random_forest": -0.009},
                      0.050: {"ridge": 0.899, "random_forest": 0.951}},
    "sweep_range_from_s": 0.025,
    "sweep_test_r2_range": (0.87, 0.98),
}

MODELS = MODEL_KEYS
# The paper's three feature subsets (Sec. 4.1), by the macro names the report uses.
SUBSET_ROLES = {"Y": ["y_m"], "Trio": ["y_m", "ay_early_m_s2", "vy_m_s"],
                "All": list(PAPER_FEATURE_COLUMNS)}

GENERATED_FILES = ("numbers", "table_metrics", "table_features", "table_comparison")


# ---------------------------------------------------------------------------------- formatting

def tex_number(value: float | None, decimals: int) -> str:
    """Fixed-point number for TeX; a negative one as \\ensuremath{-x} (a real minus sign in
    text and tables), never "-0.000"; "n/a" when missing."""
    if value is None or not np.isfinite(value):
        return "n/a"
    text = f"{value:.{decimals}f}"
    if float(text) == 0.0:
        text = text.lstrip("-")
    return f"\\ensuremath{{{text}}}" if text.startswith("-") else text


def fmt_r2(value: float | None) -> str:
    return tex_number(value, 3)


def fmt_r(value: float | None) -> str:
    return tex_number(value, 3)


def fmt_mm(value_m: float | None, decimals: int = 2) -> str:
    return tex_number(None if value_m is None else value_m * MM_PER_M, decimals)


def fmt_ms(value_s: float | None, decimals: int = 2) -> str:
    return tex_number(None if value_s is None else value_s * MS_PER_S, decimals)


def fmt_percent(fraction: float | None, decimals: int = 0) -> str:
    return tex_number(None if fraction is None else fraction * 100.0, decimals)


def fmt_int(value) -> str:
    if value is None or not np.isfinite(float(value)):
        return "n/a"
    return str(int(round(float(value))))


def fmt_plain(value: float) -> str:
    """A configuration value as written (0.01 -> 0.01, 300 -> 300, 1e-4 -> 10^{-4})."""
    if value is None:
        return "none"
    value = float(value)
    if value != 0 and (abs(value) < 1e-3 or abs(value) >= 1e5):
        return fmt_sci(value, 3)
    return f"{value:g}"


def fmt_sci(value: float | None, digits: int = 2) -> str:
    """Scientific notation: 7.3e-12 -> \\ensuremath{7.3\\times10^{-12}}; 1e-4 -> 10^{-4}."""
    if value is None or not np.isfinite(value):
        return "n/a"
    if value == 0:
        return "0"
    exponent = int(math.floor(math.log10(abs(value))))
    mantissa = value / 10**exponent
    mantissa_text = f"{mantissa:.{digits}g}"
    if mantissa_text in ("10", "-10"):
        mantissa_text, exponent = mantissa_text[:-1] or "1", exponent + 1
    if mantissa_text == "1":
        return f"\\ensuremath{{10^{{{exponent}}}}}"
    if mantissa_text == "-1":
        return f"\\ensuremath{{-10^{{{exponent}}}}}"
    return f"\\ensuremath{{{mantissa_text}\\times10^{{{exponent}}}}}"


def fmt_pm(mean: float, std: float, formatter) -> str:
    return f"{formatter(mean)}\\,$\\pm$\\,{formatter(std)}"


def fmt_range(low: float, high: float, formatter) -> str:
    """low--high; "low to high" when a minus sign would make the dash ambiguous."""
    separator = " to " if low < 0 or high < 0 else "--"
    return f"{formatter(low)}{separator}{formatter(high)}"


_TEX_SPECIALS = {"\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "$": r"\$", "#": r"\#",
                 "_": r"\_", "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}",
                 "^": r"\textasciicircum{}"}


def tex_escape(text: str) -> str:
    return "".join(_TEX_SPECIALS.get(char, char) for char in str(text))


_NUMBER_WORDS = ["Zero", "One", "Two", "Three", "Four", "Five", "Six", "Seven", "Eight", "Nine",
                 "Ten", "Eleven", "Twelve", "Thirteen", "Fourteen", "Fifteen", "Sixteen",
                 "Seventeen", "Eighteen", "Nineteen"]
_TENS_WORDS = ["", "", "Twenty", "Thirty", "Forty", "Fifty", "Sixty", "Seventy", "Eighty",
               "Ninety"]


def number_words(n: int) -> str:
    """0..999 in words for macro names (TeX control words hold letters only): 75 -> SeventyFive."""
    if not 0 <= n < 1000:
        raise ValueError(f"{n} out of range for a macro name")
    if n < 20:
        return _NUMBER_WORDS[n]
    if n < 100:
        return _TENS_WORDS[n // 10] + (_NUMBER_WORDS[n % 10] if n % 10 else "")
    rest = n % 100
    return _NUMBER_WORDS[n // 100] + "Hundred" + (number_words(rest) if rest else "")


def window_words(window_s: float) -> str:
    return number_words(int(round(window_s * MS_PER_S)))


class Macros:
    """Ordered \\newcommand definitions and \\newif flags; names letters only and unique.

    A number or label is a macro (`add`); a decision the prose of report/sections/ branches on
    is a flag (`flag`, \\newif\\if<name> set true or false); a choice among named options is
    one flag <name><option> per option, exactly one of them true (`choice`). Every flag is
    always written, also when its branch cannot be taken: TeX only recognises a conditional it
    skips over when it is defined.
    """

    def __init__(self):
        self.values: dict[str, str] = {}
        self.flags: dict[str, bool] = {}

    def _check(self, name: str) -> None:
        if not re.fullmatch(r"[A-Za-z]+", name):
            raise ValueError(f"macro name {name!r} is not letters only")
        if name in self.values or name in self.flags:
            raise ValueError(f"macro {name} defined twice")

    def add(self, name: str, value: str) -> None:
        self._check(name)
        self.values[name] = value

    def flag(self, name: str, value: bool) -> None:
        self._check(name)
        self.flags[name] = bool(value)

    def update_flags(self, flags: dict[str, bool]) -> None:
        for name, value in flags.items():
            self.flag(name, value)

    def render(self) -> str:
        lines = ["% Generated by workflow/scripts/tex_inputs.py from the results; do not edit."]
        lines += [f"\\newcommand{{\\{name}}}{{{value}}}" for name, value in self.values.items()]
        if self.flags:
            lines.append("% Decisions the templates under report/sections/ branch on.")
            lines += [f"\\newif\\if{name}\\{name}{'true' if value else 'false'}"
                      for name, value in self.flags.items()]
        return "\n".join(lines) + "\n"


def choice(name: str, value: str, options: Sequence[str]) -> dict[str, bool]:
    """The flags of a choice among `options`: {name + option: option == value}."""
    if value not in options:
        raise ValueError(f"{name}: {value!r} is not one of {list(options)}")
    return {f"{name}{option}": option == value for option in options}


def parse_macros(text: str) -> dict[str, str]:
    """Inverse of Macros.render for the \\newcommand lines (for tests and checks)."""
    return dict(re.findall(r"^\\newcommand\{\\([A-Za-z]+)\}\{(.*)\}$", text, flags=re.M))


def parse_flags(text: str) -> dict[str, bool]:
    """Inverse of Macros.render for the \\newif lines: {name: value}."""
    return {name: value == "true" for name, value in
            re.findall(r"^\\newif\\if([A-Za-z]+)\\\1(true|false)$", text, flags=re.M)}


# ---------------------------------------------------------------------------------- artifacts

@dataclass
class ReportData:
    """Everything the report quotes, read from the artifacts."""

    config: dict
    metrics: dict
    sweep: pd.DataFrame
    subsets: pd.DataFrame
    importances: pd.DataFrame
    predictions: pd.DataFrame
    drops: pd.DataFrame
    table: pd.DataFrame  # one row per included drop: main-window features, label, rho
    bed: dict
    stops: list[dict]

    @property
    def main_window_s(self) -> float:
        return float(self.config["features"]["main_window_s"])

    @property
    def quantities(self):
        fcfg = self.config["features"]
        return feature_quantities(self.main_window_s, fcfg["early_subwindow_fraction"],
                                  fcfg["late_subwindow_fraction"])


def load_report_data(config: dict, metrics: str | Path, sweep: str | Path, subsets: str | Path,
                     importances: str | Path, predictions: str | Path, drops: str | Path,
                     features: str | Path, bed: str | Path, stops: Iterable[str | Path]
                     ) -> ReportData:
    drops_table = read_drops(drops)
    window = float(config["features"]["main_window_s"])
    return ReportData(
        config=config,
        metrics=read_json(metrics),
        sweep=pd.read_csv(sweep),
        subsets=pd.read_csv(subsets),
        importances=pd.read_csv(importances),
        predictions=pd.read_csv(predictions),
        drops=drops_table,
        table=feature_table(drops_table, read_features(features, window)),
        bed=read_json(bed),
        stops=[read_json(path) for path in stops],
    )


def feature_set(text: str) -> frozenset[str]:
    """Feature names found in a subsets.csv `features` cell, whatever the separator."""
    return frozenset(t for t in re.findall(r"[A-Za-z][A-Za-z0-9_]*", str(text))
                     if t in FEATURE_COLUMNS)


def subset_scores(data: ReportData) -> list[dict]:
    """One entry per subset: name, features, {(model, mode): row}, and the paper's test R^2."""
    entries = []
    for name, rows in data.subsets.groupby("subset", sort=False):
        features = feature_set(rows["features"].iloc[0])
        paper = next((p for p in PAPER["subsets"] if frozenset(p["features"]) == features), None)
        scores = {(r.model, r.mode): r for r in rows.itertuples(index=False)}
        ordered = [c for c in FEATURE_COLUMNS if c in features]
        entries.append({"name": str(name), "features": ordered, "scores": scores,
                        "paper": paper})
    return entries


def sweep_value(data: ReportData, window_s: float, model: str, column: str = "test_r2"):
    rows = data.sweep[(np.isclose(data.sweep["window_s"], window_s, atol=1e-9))
                      & (data.sweep["model"] == model)]
    return float(rows[column].iloc[0]) if len(rows) else None


def correlations_with_label(table: pd.DataFrame) -> dict[str, float]:
    return {c: float(table[[c, LABEL_COLUMN]].corr().iloc[0, 1])
            for c in FEATURE_COLUMNS + [DENSITY_COLUMN]}


def within_band_count(data: ReportData, model: str) -> tuple[int, int]:
    """Test drops of `model` inside the +-10 % band (counted from predictions.csv)."""
    rows = data.predictions[(data.predictions["model"] == model)
                            & (data.predictions["split"] == "test")]
    inside = np.abs(rows["normalised_residual"].to_numpy()) <= RELATIVE_ERROR_BAND
    return int(inside.sum()), len(rows)


def format_best_params(params: dict) -> str:
    """Best hyperparameters as in the paper's Table 2: alpha=0.01; n=300, depth=5, min_leaf=2."""
    math_names = {"alpha": "\\alpha", "n_estimators": "n"}
    text_names = {"max_depth": "depth", "min_samples_leaf": "min\\_leaf"}
    order = ["alpha", "n_estimators", "max_depth", "min_samples_leaf"]
    plain = {key.split("__")[-1]: value for key, value in params.items()}
    keys = [k for k in order if k in plain] + sorted(k for k in plain if k not in order)
    parts = []
    for key in keys:
        value = plain[key]
        if value is None:
            text = "\\infty" if key == "max_depth" else "\\text{none}"
        elif isinstance(value, (bool, str)):
            text = f"\\text{{{tex_escape(value)}}}"
        else:
            text = fmt_plain(value)
        if key in math_names:
            parts.append(f"${math_names[key]}{{=}}{text}$")
        else:
            parts.append(f"{text_names.get(key, tex_escape(key))}${{=}}{text}$")
    return ", ".join(parts)


def format_grid(values: Sequence) -> str:
    return ", ".join(fmt_plain(v) for v in values)


# ------------------------------------------------------------------------------------- numbers

def build_macros(data: ReportData) -> Macros:
    """numbers.tex: every number the report quotes, the paper's, and the decisions of the
    sections under report/sections/ (flags of difference_decisions)."""
    m = Macros()
    for add in (_feature_symbol_macros, _campaign_macros, _window_macros, _bed_macros,
                _drop_macros, _contact_macros, _label_macros, _correlation_macros,
                _metric_macros, _sweep_macros, _subset_macros, _importance_macros):
        add(m, data)
    add_paper_macros(m)
    _difference_macros(m, data)
    return m


def _feature_symbol_macros(m: Macros, data: ReportData) -> None:
    """Symbols of the six features at the main window (the paper's \\yfif etc.)."""
    for column, quantity in data.quantities.items():
        m.add(f"Feat{feature_macro(column)}", f"\\ensuremath{{{quantity.symbol}}}")


def _campaign_macros(m: Macros, data: ReportData) -> None:
    """Campaign, split and hyperparameter grids."""
    cfg, drops, table = data.config, data.drops, data.table
    mcfg = cfg["models"]
    m.add("NDrops", fmt_int(len(drops)))
    m.add("NMissingFeatures", fmt_int(int(table[FEATURE_COLUMNS].isna().sum().sum())))
    m.add("NFeatureValues", fmt_int(table[FEATURE_COLUMNS].size))
    m.add("SchematicDensity", tex_number(float(pick_density_key(
        list(drops["density_key"]), cfg.get("figures", {}).get("schematic_density", "max"))), 1))
    m.add("NIncluded", fmt_int(int(drops["included"].sum())))
    m.add("NExcluded", fmt_int(int((~drops["included"]).sum())))
    m.add("NCapped", fmt_int(int((drops["stop_reason"] == "capped").sum())))
    m.add("DensityMin", tex_number(float(drops[DENSITY_COLUMN].min()), 2))
    m.add("DensityMax", tex_number(float(drops[DENSITY_COLUMN].max()), 2))
    m.add("CampaignDensityLow", fmt_plain(cfg["campaign"]["density_min_kg_m3"]))
    m.add("CampaignDensityHigh", fmt_plain(cfg["campaign"]["density_max_kg_m3"]))
    m.add("CampaignSeed", fmt_int(cfg["campaign"]["seed"]))
    m.add("NTrain", fmt_int(data.metrics["n_train"]))
    m.add("NTest", fmt_int(data.metrics["n_test"]))
    m.add("TestFractionPercent", fmt_percent(mcfg["test_fraction"]))
    m.add("SplitSeed", fmt_int(mcfg["split_seed"]))
    m.add("CVFolds", fmt_int(mcfg["cv_folds"]))
    m.add("RidgeAlphaGrid", format_grid(mcfg["ridge_alpha"]))
    m.add("ForestTreesGrid", format_grid(mcfg["random_forest"]["n_estimators"]))
    m.add("ForestDepthGrid", format_grid(mcfg["random_forest"]["max_depth"]))
    m.add("ForestLeafGrid", format_grid(mcfg["random_forest"]["min_samples_leaf"]))


def _window_macros(m: Macros, data: ReportData) -> None:
    """Windows, sub-windows and the relative-error band."""
    fcfg, window = data.config["features"], data.main_window_s
    m.add("BandPercent", fmt_plain(RELATIVE_ERROR_BAND * 100))
    m.add("MainWindowMs", fmt_plain(window * MS_PER_S))
    early, late = fcfg["early_subwindow_fraction"], fcfg["late_subwindow_fraction"]
    m.add("EarlyStartMs", fmt_plain(early[0] * window * MS_PER_S))
    m.add("EarlyEndMs", fmt_plain(early[1] * window * MS_PER_S))
    m.add("LateStartMs", fmt_plain(late[0] * window * MS_PER_S))
    m.add("LateEndMs", fmt_plain(late[1] * window * MS_PER_S))
    m.add("WindowListMs", ", ".join(fmt_plain(w * MS_PER_S) for w in fcfg["windows_s"]))
    m.add("FreeFallToleranceM", fmt_sci(fcfg["free_fall_tolerance_m"]))


def _bed_macros(m: Macros, data: ReportData) -> None:
    """The settled bed (bed.json) and its configuration."""
    cfg, bed = data.config, data.bed
    bcfg, mat = cfg["bed"], cfg["material"]
    m.add("BedGrainCount", fmt_int(bed["grain_count"]))
    m.add("BedYSupMm", fmt_mm(bed["y_sup_m"], 3))
    m.add("BedPackingFraction", tex_number(bed["packing_fraction"], 3))
    m.add("BedKineticEnergyJ", fmt_sci(bed["kinetic_energy_J"]))
    m.add("BedMaxGrainSpeed", fmt_sci(bed["max_grain_speed_m_s"]))
    m.add("BedSteps", fmt_int(bed["steps"]))
    m.add("BedPhysicalTimeS", tex_number(bed["physical_time_s"], 3))
    m.add("BedWallTimeS", tex_number(bed["wall_time_s"], 0))
    # Who settled the bed (bed.json): LIGGGHTS, LAMMPS, or LIGGGHTS and then LAMMPS took it over
    # (penetration/simulation/lammps.py; its engine_version is LAMMPS's, source_liggghts_version the settle's).
    m.add("BedCodeVersion", tex_escape(bed.get("liggghts_version") or bed["engine_version"]))
    m.flag("BedSettledByLammps", bed.get("settled_by") == "lammps")
    m.flag("BedImported", bed.get("engine") == "lammps" and bed.get("settled_by") == "liggghts")
    m.add("BedSourceCodeVersion", tex_escape(bed.get("source_liggghts_version", "n/a")))
    shift = bed.get("max_grain_displacement_m")
    m.add("BedImportMaxShiftUm", tex_number(shift * 1e6, 1) if shift is not None else "n/a")
    m.add("BoxXMm", fmt_plain(bed["box_x_m"] * MM_PER_M))
    m.add("BoxYMm", fmt_plain(bed["box_y_m"] * MM_PER_M))
    m.add("TimestepS", fmt_sci(bed["timestep_s"]))
    m.add("GrainDiameterMm", fmt_plain(bcfg["grain_diameter_mean_m"] * MM_PER_M))
    m.add("GrainSpreadPercent", fmt_plain(bcfg["grain_diameter_relative_spread"] * 100))
    m.add("GrainSizeClasses", fmt_int(bcfg["size_classes"]))
    m.add("GrainDensity", fmt_plain(bcfg["grain_density_kg_m3"]))
    m.add("BedSeed", fmt_int(bcfg["seed"]))
    m.add("KEThresholdPaperJ", fmt_sci(bcfg["ke_threshold_paper_J"]))
    m.add("KEThresholdRestJ", fmt_sci(bcfg["ke_threshold_rest_J"]))
    m.add("YoungsModulusPa", fmt_sci(mat["youngs_modulus_Pa"]))
    m.add("PoissonRatio", fmt_plain(mat["poisson_ratio"]))
    m.add("Restitution", fmt_plain(mat["restitution"]))
    m.add("Friction", fmt_plain(mat["friction"]))
    m.add("OutputIntervalMs", fmt_plain(cfg["simulation"]["output_interval_s"] * MS_PER_S))


def _drop_macros(m: Macros, data: ReportData) -> None:
    """Drops: their configuration and stop records."""
    dcfg, stops = data.config["drop"], data.stops
    m.add("IntruderRadiusMm", fmt_plain(dcfg["intruder_radius_m"] * MM_PER_M))
    m.add("BlockTimeMs", fmt_plain(dcfg["block_time_s"] * MS_PER_S))
    m.add("StopSpeed", fmt_plain(dcfg["stop_speed_m_s"]))
    m.add("MaxBlocks", fmt_int(dcfg["max_blocks"]))
    m.add("SnapshotTimeMs", fmt_plain(dcfg["snapshot_time_s"] * MS_PER_S))
    y0 = np.array([s["intruder_y0_m"] for s in stops])
    x0 = np.array([s["intruder_x0_m"] for s in stops])
    m.add("IntruderXZeroMm", fmt_mm(float(np.mean(x0)), 3))
    m.add("IntruderYZeroMm", fmt_mm(float(np.mean(y0)), 3))
    m.add("IntruderGapMm", fmt_mm(float(np.mean(y0)) - dcfg["intruder_radius_m"]
                                  - data.bed["y_sup_m"], 3))
    drop_dt = {round(s["physical_time_s"] / s["steps"], 15) for s in stops}
    drop_dt_s = next(iter(drop_dt))
    m.add("DropTimestepS", fmt_sci(drop_dt_s) if len(drop_dt) == 1 else "mixed")
    wall = np.array([s["wall_time_s"] for s in stops])
    m.add("CampaignWallTimeH", tex_number(float(wall.sum()) / 3600.0, 1))
    m.add("DropWallTimeMeanS", tex_number(float(wall.mean()), 0))
    blocks = data.drops["blocks_run"]
    m.add("BlocksRunMin", fmt_int(blocks.min()))
    m.add("BlocksRunMax", fmt_int(blocks.max()))
    # How the drops ran (the Methods say which campaign this is): the contact constants from the
    # config, the shared free fall from the stop records (a drop that resumed from one says so).
    engines = {s.get("engine", "liggghts") for s in stops}
    if len(engines) != 1:
        raise ValueError(f"the drops' stop records name more than one engine ({sorted(engines)})")
    lammps = engines == {"lammps"}
    m.flag("EngineLammps", lammps)
    m.add("DropEngine", "LAMMPS" if lammps else "LIGGGHTS")
    versions = {s.get("engine_version") or s.get("liggghts_version", "unknown") for s in stops}
    m.add("DropCodeVersion", tex_escape(", ".join(sorted(versions))))
    # The settle's code is the drops' (one line in the metadata table), or the drops ran elsewhere.
    m.flag("DropCodeIsBedCode", versions == {data.bed.get("liggghts_version")})
    hooke = data.config.get("liggghts", {}).get("hooke_constants", ABSENT_MEANS["liggghts.hooke_constants"])
    m.flag("HookeTable", hooke == "per_type_pair" and not lammps)
    falls = {s.get("shared_free_fall_steps") for s in stops}
    if len(falls) != 1:
        raise ValueError(f"the drops' stop records disagree on the shared free fall (steps {sorted(map(str, falls))})")
    fall_steps = falls.pop()
    m.flag("SharedFreeFall", fall_steps is not None)
    m.add("FreeFallMs", fmt_plain((fall_steps or 0) * drop_dt_s * MS_PER_S))


def _contact_macros(m: Macros, data: ReportData) -> None:
    """Contact times over all drops (as the paper's 26.16 +- 0.43 ms)."""
    drops = data.drops
    for kind, name in (("geometric", "Geom"), ("kinematic", "Kin")):
        values = drops[f"contact_time_{kind}_s"].dropna()
        m.add(f"Contact{name}MeanMs", fmt_ms(values.mean()))
        m.add(f"Contact{name}StdMs", fmt_ms(values.std(ddof=1) if len(values) > 1 else 0.0))
        m.add(f"Contact{name}MinMs", fmt_ms(values.min()))
        m.add(f"Contact{name}MaxMs", fmt_ms(values.max()))
    m.add("PostImpactMinMs",
          fmt_ms(data.main_window_s - drops["contact_time_geometric_s"].max(), 1))


def _label_macros(m: Macros, data: ReportData) -> None:
    """The label over the drops the models use."""
    table = data.table
    label = table[LABEL_COLUMN]
    m.add("LabelMinMm", fmt_mm(label.min(), 1))
    m.add("LabelMaxMm", fmt_mm(label.max(), 1))
    m.add("LabelMeanMm", fmt_mm(label.mean(), 1))
    m.add("LabelMedianMm", fmt_mm(label.median(), 1))
    m.add("TimeOfMaxMinMs", fmt_ms(table["time_of_max_penetration_s"].min(), 0))
    m.add("TimeOfMaxMaxMs", fmt_ms(table["time_of_max_penetration_s"].max(), 0))


def _correlation_macros(m: Macros, data: ReportData) -> None:
    """Correlations with the label, and the collinearity among the four vertical features."""
    table = data.table
    correlations = correlations_with_label(table)
    for column in FEATURE_COLUMNS:
        m.add(f"CorrLabel{feature_macro(column)}", fmt_r(correlations[column]))
    m.add("CorrLabelRho", fmt_r(correlations[DENSITY_COLUMN]))
    vertical = ["y_m", "vy_m_s", "ay_early_m_s2", "ay_late_m_s2"]
    pairs = table[vertical].corr().abs().to_numpy()[np.triu_indices(len(vertical), 1)]
    m.add("CollinearMaxAbsR", fmt_r(float(np.nanmax(pairs)) if np.isfinite(pairs).any()
                                    else None))


def _metric_macros(m: Macros, data: ReportData) -> None:
    """Main-window metrics (the paper's Table 2)."""
    for model in MODELS:
        scores = data.metrics["models"][model]
        prefix = MODEL_MACROS[model]
        m.add(f"{prefix}CVRsq", fmt_r2(scores["cv_r2_mean"]))
        m.add(f"{prefix}CVRsqStd", fmt_r2(scores["cv_r2_std"]))
        m.add(f"{prefix}TrainRsq", fmt_r2(scores["train_r2"]))
        m.add(f"{prefix}TestRsq", fmt_r2(scores["test_r2"]))
        m.add(f"{prefix}TestMAEMm", fmt_mm(scores["test_mae_m"]))
        m.add(f"{prefix}TestRMSEMm", fmt_mm(scores["test_rmse_m"]))
        m.add(f"{prefix}WithinTenPercent", fmt_percent(scores["fraction_within_10pct"]))
        m.add(f"{prefix}WithinTenCount",
              fmt_int(scores["fraction_within_10pct"] * data.metrics["n_test"]))
        m.add(f"{prefix}BestParams", format_best_params(scores["best_params"]))


def _sweep_macros(m: Macros, data: ReportData) -> None:
    """Window sweep, and its range from the paper's 25 ms on."""
    for window_s in sorted(data.sweep["window_s"].unique()):
        for model in MODELS:
            value = sweep_value(data, window_s, model)
            if value is not None:
                m.add(f"Sweep{MODEL_MACROS[model]}TestRsq{window_words(window_s)}", fmt_r2(value))
    late_windows = data.sweep[data.sweep["window_s"] >= PAPER["sweep_range_from_s"] - 1e-9]
    m.add("SweepRangeFromMs", fmt_plain(PAPER["sweep_range_from_s"] * MS_PER_S))
    m.add("SweepRsqLow", fmt_r2(late_windows["test_r2"].min() if len(late_windows) else None))
    m.add("SweepRsqHigh", fmt_r2(late_windows["test_r2"].max() if len(late_windows) else None))
    first_window = float(data.sweep["window_s"].min())
    m.add("SweepFirstWindowMs", fmt_plain(first_window * MS_PER_S))
    for model in MODELS:
        m.add(f"Sweep{MODEL_MACROS[model]}TestRsqFirst",
              fmt_r2(sweep_value(data, first_window, model)))


def _subset_macros(m: Macros, data: ReportData) -> None:
    """Feature subsets, named by the paper's three (matched on their features, not on the
    config's names): Y = {y}, Trio = {y, ay_early, vy}, All = the six."""
    entries = subset_scores(data)
    for role, features in SUBSET_ROLES.items():
        entry = next((e for e in entries if set(e["features"]) == set(features)), None)
        for model in MODELS:
            for mode, suffix in (("fixed_hyperparameters", ""), ("retuned", "Retuned")):
                row = entry["scores"].get((model, mode)) if entry else None
                m.add(f"Subset{role}{MODEL_MACROS[model]}TestRsq{suffix}",
                      fmt_r2(row.test_r2 if row is not None else None))


def _importance_macros(m: Macros, data: ReportData) -> None:
    """Random Forest impurity importances and the share of the paper's three-feature subset."""
    impurity = data.importances[(data.importances["model"] == "random_forest")
                                & (data.importances["kind"] == "impurity")]
    shares = dict(zip(impurity["feature"], impurity["value"] / impurity["value"].sum()))
    for column in FEATURE_COLUMNS:
        m.add(f"ForestImportance{feature_macro(column)}", tex_number(shares.get(column), 3))
    trio = ("y_m", "ay_early_m_s2", "vy_m_s")
    m.add("ForestImportanceTrioPercent",
          fmt_percent(sum(shares.get(c, np.nan) for c in trio), 1))


def add_paper_macros(m: Macros) -> None:
    """The paper's numbers as macros (PaperRidgeTestRsq, ...), formatted like the reproduction."""
    p = PAPER
    m.add("PaperNDrops", fmt_int(p["n_drops"]))
    m.add("PaperGrainCount", fmt_int(p["grain_count"]))
    m.add("PaperYSupMm", fmt_mm(p["y_sup_m"], 3))
    m.add("PaperIntruderYZeroMm", fmt_mm(p["intruder_y0_m"], 3))
    m.add("PaperContactMeanMs", fmt_ms(p["contact_time_mean_s"]))
    m.add("PaperContactStdMs", fmt_ms(p["contact_time_std_s"]))
    m.add("PaperContactMinMs", fmt_ms(p["contact_time_min_s"]))
    m.add("PaperContactMaxMs", fmt_ms(p["contact_time_max_s"]))
    m.add("PaperPostImpactMinMs", fmt_ms(p["post_impact_min_s"], 1))
    for column, r in p["correlation_with_label"].items():
        m.add(f"PaperCorrLabel{feature_macro(column)}", fmt_r(r))
    m.add("PaperNTrain", fmt_int(p["n_train"]))
    m.add("PaperNTest", fmt_int(p["n_test"]))
    _paper_model_macros(m)
    m.add("PaperForestImportanceTrioPercent", fmt_percent(p["subset_importance_share"], 1))
    m.add("PaperForestTrainRsq", fmt_r2(p["models"]["random_forest"]["train_r2"]))
    m.add("PaperForestWithinTenPercent", fmt_percent(p["forest_within_10pct_fraction"]))
    m.add("PaperForestWithinTenCount", fmt_int(p["forest_within_10pct_count"]))
    m.add("PaperLabelMinMm", fmt_mm(p["label_range_m"][0], 0))
    m.add("PaperLabelMaxMm", fmt_mm(p["label_range_m"][1], 0))
    m.add("PaperSweepRsqLow", tex_number(p["sweep_test_r2_range"][0], 2))
    m.add("PaperSweepRsqHigh", tex_number(p["sweep_test_r2_range"][1], 2))
    first_window = min(p["sweep_test_r2"])
    m.add("PaperSweepFirstWindowMs", fmt_plain(first_window * MS_PER_S))
    m.add("PaperSweepRsqFirst", fmt_r2(p["sweep_test_r2"][first_window]["ridge"]))
    m.add("PaperCollinearMaxAbsR", tex_number(p["collinearity_max_r"], 2))


def _paper_model_macros(m: Macros) -> None:
    """The paper's Table 2 and its three feature subsets."""
    for model, scores in PAPER["models"].items():
        prefix = "Paper" + MODEL_MACROS[model]
        m.add(f"{prefix}CVRsq", fmt_r2(scores["cv_r2_mean"]))
        m.add(f"{prefix}TestRsq", fmt_r2(scores["test_r2"]))
        m.add(f"{prefix}TestMAEMm", fmt_mm(scores["test_mae_m"]))
        m.add(f"{prefix}TestRMSEMm", fmt_mm(scores["test_rmse_m"]))
        m.add(f"{prefix}BestParams", format_best_params(scores["best_params"]))
    for role, features in SUBSET_ROLES.items():
        paper = next(e for e in PAPER["subsets"] if set(e["features"]) == set(features))
        for model in MODELS:
            m.add(f"PaperSubset{role}{MODEL_MACROS[model]}TestRsq", fmt_r2(paper[model]))


# -------------------------------------------------------------------------------------- tables

def metrics_table(data: ReportData) -> str:
    """The paper's Table 2: model, best hyperparameters, CV R^2, test R^2, MAE, RMSE."""
    lines = [
        r"\begin{tabular}{@{}llcccc@{}}",
        r"\toprule",
        r"\textbf{Model} & \textbf{Best hyperparameters} & \textbf{CV $R^2$ (train)} & "
        r"\textbf{Test $R^2$} & \textbf{MAE (mm)} & \textbf{RMSE (mm)} \\",
        r"\midrule",
    ]
    for model in MODELS:
        s = data.metrics["models"][model]
        lines.append(f"{MODEL_NAMES[model]} & {format_best_params(s['best_params'])} & "
                     f"{fmt_pm(s['cv_r2_mean'], s['cv_r2_std'], fmt_r2)} & {fmt_r2(s['test_r2'])}"
                     f" & {fmt_mm(s['test_mae_m'])} & {fmt_mm(s['test_rmse_m'])} \\\\")
    lines += [r"\bottomrule", r"\end{tabular}"]
    return "\n".join(lines) + "\n"


def features_table(data: ReportData) -> str:
    """The paper's Table 1 (symbol, definition, interpretation) and each feature's range here."""
    cfg = data.config["features"]
    window = WindowText(data.main_window_s, cfg["early_subwindow_fraction"], cfg["late_subwindow_fraction"])
    lines = [
        # Ragged p-columns keep the wide text columns inside the text width (needs `array`).
        r"\begin{tabular}{@{}l>{\raggedright\arraybackslash}p{0.25\linewidth}"
        r">{\raggedright\arraybackslash}p{0.30\linewidth}r@{}}",
        r"\toprule",
        r"\textbf{Feature} & \textbf{Definition} & \textbf{Physical interpretation} & "
        r"\textbf{Range here} \\",
        r"\midrule",
    ]
    for column, quantity in data.quantities.items():
        values = data.table[column] * quantity.scale
        unit = quantity.unit
        decimals = _decimals_for(values)
        entry = feature(column)
        lines.append(f"${quantity.symbol}$ & {entry.definition(window)} & "
                     f"{entry.interpretation} & "
                     f"{tex_number(values.min(), decimals)} to "
                     f"{tex_number(values.max(), decimals)} {unit} \\\\")
    lines += [r"\bottomrule", r"\end{tabular}"]
    return "\n".join(lines) + "\n"


def _decimals_for(values: pd.Series, significant: int = 3) -> int:
    """Decimals that resolve the spread of `values` to about `significant` digits."""
    spread = float(np.nanmax(values) - np.nanmin(values)) if len(values) else 0.0
    if spread <= 0 or not np.isfinite(spread):
        spread = float(np.nanmax(np.abs(values))) if len(values) else 1.0
    if spread <= 0 or not np.isfinite(spread):
        return 2
    return int(min(6, max(0, significant - 1 - math.floor(math.log10(spread)))))


class _ComparisonRows:
    """Rows of the comparison table: Quantity | paper Ridge, RF | this work Ridge, RF."""

    DASH = "---"

    def __init__(self):
        self.rows: list[str] = []

    def section(self, title: str) -> None:
        self.rows.append(r"\midrule")
        self.rows.append(f"\\multicolumn{{5}}{{@{{}}l}}{{\\emph{{{title}}}}} \\\\")

    def per_model(self, label: str, paper: dict, ours: dict) -> None:
        cells = [label] + [paper.get(m, self.DASH) for m in MODELS] + [ours[m] for m in MODELS]
        self.rows.append(" & ".join(cells) + r" \\")

    def shared(self, label: str, paper: str, ours: str) -> None:
        self.rows.append(f"{label} & \\multicolumn{{2}}{{c}}{{{paper}}} & "
                         f"\\multicolumn{{2}}{{c}}{{{ours}}} \\\\")


def comparison_table(data: ReportData) -> str:
    """This reproduction beside the paper: metrics, subsets, sweep, contact time, label, r."""
    table = _ComparisonRows()
    for add in (_comparison_metrics, _comparison_subsets, _comparison_sweep, _comparison_data):
        add(table, data)
    header = [
        r"\begin{tabular}{@{}lcccc@{}}",
        r"\toprule",
        r" & \multicolumn{2}{c}{\textbf{Paper}} & \multicolumn{2}{c}{\textbf{This work}} \\",
        r"\cmidrule(lr){2-3}\cmidrule(l){4-5}",
        r"\textbf{Quantity} & Ridge & RF & Ridge & RF \\",
    ]
    return "\n".join(header + table.rows + [r"\bottomrule", r"\end{tabular}"]) + "\n"


def _comparison_metrics(table: _ComparisonRows, data: ReportData) -> None:
    """The main window: Table 2 of the paper beside ours."""
    metrics, pm, paper = data.metrics["models"], PAPER["models"], PAPER
    table.section(f"Main window $T_{{\\mathrm{{MAX}}}}={data.main_window_s * MS_PER_S:g}$~ms, "
                  f"{data.metrics['n_train']} train / {data.metrics['n_test']} test drops "
                  f"(paper: {paper['n_train']} / {paper['n_test']})")

    def row(label, key, formatter, paper_models=MODELS):
        table.per_model(label, {m: formatter(pm[m][key]) for m in paper_models if key in pm[m]},
                        {m: formatter(metrics[m][key]) for m in MODELS})

    row("CV $R^2$ (train), mean", "cv_r2_mean", fmt_r2)
    row("CV $R^2$ (train), std", "cv_r2_std", fmt_r2, paper_models=())
    row("Train $R^2$", "train_r2", fmt_r2)
    row("Test $R^2$", "test_r2", fmt_r2)
    row("Test MAE (mm)", "test_mae_m", fmt_mm)
    row("Test RMSE (mm)", "test_rmse_m", fmt_mm)
    table.per_model(f"Test within $\\pm{RELATIVE_ERROR_BAND * 100:g}$\\,\\% (\\%)",
                    {"random_forest": fmt_percent(paper["forest_within_10pct_fraction"])},
                    {m: fmt_percent(metrics[m]["fraction_within_10pct"]) for m in MODELS})


def _comparison_subsets(table: _ComparisonRows, data: ReportData) -> None:
    """Test R^2 of each feature subset, fixed hyperparameters (retuned in brackets)."""
    table.section("Feature subsets, test $R^2$ (fixed hyperparameters; retuned in brackets)")
    quantities = data.quantities
    for entry in subset_scores(data):
        if set(entry["features"]) == set(FEATURE_COLUMNS):
            label = "all six features"
        else:
            label = "$\\{" + ", ".join(quantities[c].symbol for c in entry["features"]) + "\\}$"
        paper = {m: fmt_r2(entry["paper"][m]) for m in MODELS} if entry["paper"] else {}
        table.per_model(label, paper, {m: _subset_cell(entry, m) for m in MODELS})


def _subset_cell(entry: dict, model: str) -> str:
    fixed = entry["scores"].get((model, "fixed_hyperparameters"))
    retuned = entry["scores"].get((model, "retuned"))
    text = fmt_r2(fixed.test_r2) if fixed is not None else _ComparisonRows.DASH
    return text + (f" ({fmt_r2(retuned.test_r2)})" if retuned is not None else "")


def _comparison_sweep(table: _ComparisonRows, data: ReportData) -> None:
    """Test R^2 per window, and the range from the paper's 25 ms on."""
    paper = PAPER
    table.section("Window sweep, test $R^2$")
    for window_s in sorted(data.sweep["window_s"].unique()):
        paper_window = next((v for w, v in paper["sweep_test_r2"].items()
                             if math.isclose(w, window_s, abs_tol=1e-9)), {})
        table.per_model(f"$T_{{\\mathrm{{MAX}}}}={window_s * MS_PER_S:g}$~ms",
                        {m: fmt_r2(v) for m, v in paper_window.items()},
                        {m: fmt_r2(sweep_value(data, window_s, m)) for m in MODELS})
    late = data.sweep[data.sweep["window_s"] >= paper["sweep_range_from_s"] - 1e-9]["test_r2"]
    table.shared(
        f"range for $T_{{\\mathrm{{MAX}}}}\\geq{paper['sweep_range_from_s'] * MS_PER_S:g}$~ms",
        fmt_range(*paper["sweep_test_r2_range"], lambda v: f"{v:.2f}"),
        fmt_range(late.min(), late.max(), fmt_r2) if len(late) else _ComparisonRows.DASH)


def _comparison_data(table: _ComparisonRows, data: ReportData) -> None:
    """Contact times, label range, bed surface, grains and correlations with the label."""
    paper = PAPER
    table.section(f"Data ({int(data.drops['included'].sum())} of {len(data.drops)} drops used; "
                  f"paper: {paper['n_drops']})")
    contact = data.drops["contact_time_geometric_s"].dropna()
    kinematic = data.drops["contact_time_kinematic_s"].dropna()
    table.shared("Contact time, geometric (ms)",
                 fmt_pm(paper["contact_time_mean_s"], paper["contact_time_std_s"], fmt_ms),
                 fmt_pm(contact.mean(), _sd(contact), fmt_ms))
    table.shared("Contact time range (ms)",
                 fmt_range(paper["contact_time_min_s"], paper["contact_time_max_s"], fmt_ms),
                 fmt_range(contact.min(), contact.max(), fmt_ms))
    table.shared("Contact time, kinematic (ms)", _ComparisonRows.DASH,
                 fmt_pm(kinematic.mean(), _sd(kinematic), fmt_ms))
    label = data.table[LABEL_COLUMN]
    table.shared("Label $d_{\\mathrm{pen}}$ range (mm)",
                 "$\\approx$\\," + fmt_range(*paper["label_range_m"], lambda v: fmt_mm(v, 0)),
                 fmt_range(label.min(), label.max(), lambda v: fmt_mm(v, 1)))
    table.shared("Bed surface $y_{\\mathrm{sup}}$ (mm)", fmt_mm(paper["y_sup_m"], 3),
                 fmt_mm(data.bed["y_sup_m"], 3))
    table.shared("Grains", fmt_int(paper["grain_count"]), fmt_int(data.bed["grain_count"]))
    correlations = correlations_with_label(data.table)
    for column in FEATURE_COLUMNS:
        in_paper = paper["correlation_with_label"].get(column)  # none for a feature added here
        table.shared(f"Pearson $r({data.quantities[column].symbol},\\,d_{{\\mathrm{{pen}}}})$",
                     _ComparisonRows.DASH if in_paper is None else fmt_r(in_paper),
                     fmt_r(correlations[column]))


def _sd(values: pd.Series) -> float:
    """Sample standard deviation; 0 for a single value."""
    return values.std(ddof=1) if len(values) > 1 else 0.0


# ---------------------------------------------------------------------------- differences
# What differs from the paper: report/sections/differences.tex holds the sentences; these
# functions make the decisions it branches on (flags of numbers.tex) and the numbers that only
# that paragraph quotes.

TIE_R2 = 0.005  # test R^2 of the two models closer than this: they score alike
SMALL_SHIFT_R2 = 0.03  # test R^2 within this of the paper's: "within" it
CONTACT_SPREADS = 2  # contact times agree within this many standard deviations of the drops
LABEL_TOLERANCE_M = 0.003  # an end of the label range agrees within this
NO_POWER_R2 = 0.2  # a window scoring below this has no predictive power
SUFFICES_R2 = 0.02  # y alone "suffices" within this of all six features
LEADERS = ("Forest", "Tie", "Ridge", "Undefined")
BAND_COMPARISONS = ("More", "Fewer", "Same")


def difference_decisions(data: ReportData) -> dict[str, bool]:
    """Every flag of report/sections/differences.tex, by name."""
    return {**leader_decisions(data), **shift_decisions(data), **contact_decisions(data),
            **label_decisions(data), **first_window_decisions(data),
            **subset_y_decisions(data), **band_decisions(data), **correlation_decisions(data),
            **exclusion_decisions(data)}


def leader_decisions(data: ReportData) -> dict[str, bool]:
    """Which model scores higher on the test drops (TestLeader: Forest, Tie, Ridge, Undefined)."""
    metrics = data.metrics["models"]
    ridge, forest = metrics["ridge"]["test_r2"], metrics["random_forest"]["test_r2"]
    if not (np.isfinite(forest) and np.isfinite(ridge)):
        leader = "Undefined"
    elif forest > ridge + TIE_R2:
        leader = "Forest"
    elif abs(forest - ridge) <= TIE_R2:
        leader = "Tie"
    else:
        leader = "Ridge"
    return choice("TestLeader", leader, LEADERS)


def _test_shifts(data: ReportData) -> dict[str, float]:
    """Test R^2 here minus the paper's, per model."""
    return {m: data.metrics["models"][m]["test_r2"] - PAPER["models"][m]["test_r2"]
            for m in MODELS}


def _largest_shift(data: ReportData) -> float:
    return max(abs(v) for v in _test_shifts(data).values())


def _cv_spread(data: ReportData) -> float:
    return max(data.metrics["models"][m]["cv_r2_std"] for m in MODELS)


def shift_decisions(data: ReportData) -> dict[str, bool]:
    """Whether the test scores move from the paper's measurably (TestShiftKnown) and by little
    (TestShiftSmall), in which direction per model, and whether by more than twice the
    fold-to-fold spread of the CV."""
    shifts, largest = _test_shifts(data), _largest_shift(data)
    known = bool(np.isfinite(largest))
    above = {m: bool(shifts[m] > 0) for m in MODELS}
    flags = {"TestShiftKnown": known, "TestShiftSmall": known and largest <= SMALL_SHIFT_R2}
    flags.update({f"{MODEL_MACROS[m]}TestAbovePaper": above[m] for m in MODELS})
    flags["TestShiftSameWay"] = len(set(above.values())) == 1
    flags["TestShiftAboveCVSpread"] = bool(largest > 2 * _cv_spread(data))
    return flags


def _contact_difference_s(data: ReportData) -> float:
    contact = data.drops["contact_time_geometric_s"].dropna()
    return float(contact.mean() - PAPER["contact_time_mean_s"])


def contact_decisions(data: ReportData) -> dict[str, bool]:
    """Whether the geometric contact time agrees with the paper's, and if not which way."""
    contact = data.drops["contact_time_geometric_s"].dropna()
    spread = max(PAPER["contact_time_std_s"],
                 float(contact.std(ddof=1)) if len(contact) > 1 else 0.0)
    difference = _contact_difference_s(data)
    return {"ContactAgrees": bool(abs(difference) <= CONTACT_SPREADS * spread),
            "ContactLater": bool(difference > 0)}


def label_decisions(data: ReportData) -> dict[str, bool]:
    """Whether each end of the label range agrees with the paper's, and if not which way."""
    label = data.table[LABEL_COLUMN]
    low_paper, high_paper = PAPER["label_range_m"]
    low = bool(abs(label.min() - low_paper) <= LABEL_TOLERANCE_M)
    high = bool(abs(label.max() - high_paper) <= LABEL_TOLERANCE_M)
    return {"LabelRangeAgrees": low and high, "LabelLowAgrees": low, "LabelHighAgrees": high,
            "LabelLowBelowPaper": bool(label.min() < low_paper),
            "LabelHighAbovePaper": bool(label.max() > high_paper)}


def _first_window_scores(data: ReportData) -> list[float]:
    """Finite test R^2 of the models at the earliest window of the sweep."""
    first = float(data.sweep["window_s"].min())
    scores = [sweep_value(data, first, m) for m in MODELS]
    return [s for s in scores if s is not None and np.isfinite(s)]


def first_window_decisions(data: ReportData) -> dict[str, bool]:
    """Whether the earliest window is scored, predicts at all, and ends before any contact."""
    scores = _first_window_scores(data)
    contact = data.drops["contact_time_geometric_s"].dropna()
    first = float(data.sweep["window_s"].min())
    return {"SweepFirstScored": bool(scores),
            "SweepFirstPredicts": bool(scores) and max(scores) >= NO_POWER_R2,
            "SweepFirstBeforeContact": bool(first < float(contact.min())) if len(contact)
            else False}


def _subset_y_forest_r2(data: ReportData) -> float | None:
    """Random Forest's test R^2 on y alone (fixed hyperparameters), if it was run."""
    entry = next((e for e in subset_scores(data) if e["features"] == ["y_m"]), None)
    row = entry["scores"].get(("random_forest", "fixed_hyperparameters")) if entry else None
    return None if row is None else float(row.test_r2)


def subset_y_decisions(data: ReportData) -> dict[str, bool]:
    """Whether y alone is scored, and whether it does about as well as all six features."""
    value = _subset_y_forest_r2(data)
    forest = data.metrics["models"]["random_forest"]["test_r2"]
    scored = value is not None and bool(np.isfinite(value)) and bool(np.isfinite(forest))
    return {"SubsetYScored": scored,
            "SubsetYSuffices": scored and value >= forest - SUFFICES_R2}


def band_decisions(data: ReportData) -> dict[str, bool]:
    """Random Forest's share within the band against the paper's (More, Fewer, Same)."""
    inside = data.metrics["models"]["random_forest"]["fraction_within_10pct"]
    paper = PAPER["forest_within_10pct_fraction"]
    comparison = ("More" if inside > paper + 1e-9 else "Fewer" if inside < paper - 1e-9
                  else "Same")
    return choice("ForestBandVsPaper", comparison, BAND_COMPARISONS)


def _leading_feature(data: ReportData) -> str:
    """The feature with the largest |r| with the label."""
    correlations = correlations_with_label(data.table)
    return max(FEATURE_COLUMNS, key=lambda c: abs(correlations[c])
               if np.isfinite(correlations[c]) else -1)


def correlation_decisions(data: ReportData) -> dict[str, bool]:
    """Whether any feature correlates with the label at all, and whether y leads, as there."""
    leading = _leading_feature(data)
    return {"CorrLeadDefined": bool(np.isfinite(correlations_with_label(data.table)[leading])),
            "CorrLeadIsY": leading == "y_m"}


def exclusion_decisions(data: ReportData) -> dict[str, bool]:
    """Whether drops were left out (capped), and whether exactly one."""
    excluded = int((~data.drops["included"]).sum())
    return {"AnyExcluded": excluded > 0, "OneExcluded": excluded == 1}


def _difference_macros(m: Macros, data: ReportData) -> None:
    """The numbers and labels only the differences paragraph quotes, and its flags."""
    m.add("TestShiftMax", fmt_r2(_largest_shift(data)))
    m.add("CVRsqStdMax", fmt_r2(_cv_spread(data)))
    m.add("ContactShiftMs", fmt_ms(abs(_contact_difference_s(data)), 1))
    scores = _first_window_scores(data)
    m.add("SweepFirstBestRsq", fmt_r2(max(scores) if scores else None))
    leading = feature_macro(_leading_feature(data))
    m.add("CorrLeadFeature", f"\\Feat{leading}")
    m.add("CorrLeadValue", f"\\CorrLabel{leading}")
    m.update_flags(difference_decisions(data))


# ---------------------------------------------------------------------------------- writing

def write_generated(texts: dict[str, str], names, outputs) -> None:
    """Write texts[name] to outputs[name] for every name, each atomically; every name needs a path."""
    missing = set(names) - set(outputs)
    if missing:
        raise ValueError(f"no output path for {sorted(missing)}")
    for name in names:
        with atomic_path(outputs[name]) as tmp:
            tmp.write_text(texts[name])


def write_tex_inputs(data: ReportData, outputs: dict[str, str | Path]) -> None:
    """Write every generated file; `outputs` maps each name of GENERATED_FILES to its path."""
    texts = {
        "numbers": build_macros(data).render(),
        "table_metrics": metrics_table(data),
        "table_features": features_table(data),
        "table_comparison": comparison_table(data),
    }
    write_generated(texts, GENERATED_FILES, outputs)
