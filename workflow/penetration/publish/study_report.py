"""The generated TeX of a study's report: macros (numbers and flags) and table bodies.

The prose is in report/studies/ (study.tex, and impact_scaling.tex for a study with that
analysis); it quotes only the macros written here and branches on their flags. Names of the
macros: letters only (publish/report.py Macros).
"""
from __future__ import annotations

import math
from typing import Mapping

import numpy as np
import pandas as pd

from penetration.learning.study_comparison import CONTACT_TIME_COLUMNS, as_level, typed_levels
from penetration.publish.report import Macros, fmt_int, fmt_mm, fmt_ms, fmt_r2, tex_escape, tex_number
from penetration.publish.study_sections import STUDY_SECTIONS
from penetration.vocabulary import (LABEL_COLUMN, LABEL_QUANTITY, LEVEL_PREFIX, MM_PER_M, MODEL_NAMES, MS_PER_S,
                                    WINDOW_ORIGINS, Quantity, feature_quantities)

ORIGIN_MACROS = {"release": "Release", "reference_gap": "ReferenceGap"}
PROTOCOL_TEXT = {"paper_split": "paper's split", "leave_level_out": "level left out",
                 "train_on_level": "level only"}
# Where the density law is fitted in the prose: a fitted exponent "agrees" with the law when the
# law's value lies inside its interval.
Z_CHAOS_LIMIT = 2.0


def _camel(text: str) -> str:
    return "".join(part.capitalize() for part in text.replace(".", "_").split("_") if part.isalpha())


def display_level(value, key: str, space: str = " ") -> str:
    """A level as tables and legends show it: lengths in mm (after `space`), seeds in full,
    others as %g (5e+06); a name (a key with named choices) with spaces for its underscores, a
    true-or-false level as true or false."""
    value = as_level(value)
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, str):
        return value.replace("_", " ")
    if key.endswith("_m"):
        return f"{value * MM_PER_M:g}{space}mm"
    return str(int(value)) if key.endswith("seed") else f"{value:g}"


def tex_level(value: float, key: str) -> str:
    """display_level with TeX's thin space before a unit."""
    return display_level(value, key, "\\,")


def study_macros(name: str, spec: Mapping, summary: Mapping, drops: pd.DataFrame, scores: pd.DataFrame,
                 window_s: float, confidence: float) -> Macros:
    """confidence: of the bootstrap intervals (config beyond.uncertainty.confidence)."""
    m = Macros()
    m.add("StudyName", tex_escape(name))
    m.add("StudyDescription", tex_escape(spec["description"]))
    own = drops[~drops["twin_only"]] if "twin_only" in drops else drops
    m.add("StudyDrops", fmt_int(len(own)))
    m.add("StudyTwinOnlyDrops", fmt_int(len(drops) - len(own)))
    m.add("StudyCampaignDrops", fmt_int(summary["in_campaign"]))
    m.add("StudyNewDrops", fmt_int(summary["drops"] - summary["in_campaign"]))
    m.add("StudyIncludedDrops", fmt_int(int(own["included"].sum())))
    m.add("StudyWindowMs", f"{window_s * 1e3:g}")
    m.add("StudyReferenceGapMm", f"{summary['reference_gap_m'] * MM_PER_M:g}")
    # A config key may break after its dot (simulation.drop_timestep_s is wider than a margin).
    breakable = {f["label"]: tex_escape(f["key"]).replace(".", ".\\allowbreak ") for f in summary["factors"]}
    factors = [f"{tex_escape(f['label'])} (\\texttt{{{breakable[f['label']]}}}, "
               f"{drops[LEVEL_PREFIX + f['label']].nunique()} levels)" for f in summary["factors"]]
    m.add("StudyFactors", "; ".join(factors))
    for origin, macro in ORIGIN_MACROS.items():
        paper = scores[(scores["window_origin"] == origin) & (scores["protocol"] == "paper_split")]
        for model, model_macro in (("ridge", "Ridge"), ("random_forest", "Forest")):
            row = paper[paper["model"] == model]
            m.add(f"Study{model_macro}TestRsq{macro}", fmt_r2(float(row["test_r2"].iloc[0]) if len(row) else None))
            for protocol, protocol_macro in (("train_on_level", "TrainOnLevel"), ("leave_level_out", "LeaveLevelOut")):
                split = scores[(scores["window_origin"] == origin) & (scores["protocol"] == protocol)
                               & (scores["model"] == model)]["test_r2"]
                for end, value in (("Min", split.min() if len(split) else None), ("Max", split.max() if len(split) else None)):
                    m.add(f"Study{model_macro}{protocol_macro}Rsq{macro}{end}", fmt_r2(value))
    m.flag("StudyHasScores", not scores.empty)
    m.add("StudyConfidencePercent", f"{confidence * 100:g}")
    m.flag("StudyHasLevelSplits", bool((scores["protocol"] != "paper_split").any()))
    m.flag("StudyHasImpactScaling", "impact_scaling" in spec.get("analyses", []))
    m.flag("StudyHasEngineComparison", "engine_comparison" in spec.get("analyses", []))
    return m


CONTACT_QUANTITIES = {
    "contact_time_geometric_s": Quantity(r"t_{c}^{\mathrm{geom}}", "ms", MS_PER_S),
    "contact_time_kinematic_s": Quantity(r"t_{c}", "ms", MS_PER_S),
}
assert set(CONTACT_QUANTITIES) == set(CONTACT_TIME_COLUMNS)


def cell_quantities(window_s: float, early_fraction, late_fraction) -> dict:
    """How the label, the features of one window and the contact times are shown (the cells'
    quantities, study_comparison.CELL_QUANTITIES)."""
    return {LABEL_COLUMN: LABEL_QUANTITY, **feature_quantities(window_s, early_fraction, late_fraction),
            **CONTACT_QUANTITIES}


def cell_macros(m: Macros, cells: pd.DataFrame, pooled: pd.DataFrame, floor: Mapping[str, float], origin: str) -> None:
    """The cells and their replicates, for the prose: counts, the label's spread pooled within
    the cells against the campaign's chaos floor (floor: study_comparison.chaos_floor)."""
    label = cells[(cells["window_origin"] == origin) & (cells["quantity"] == LABEL_COLUMN)]
    counts = label["n"].astype(int)
    m.add("StudyCells", fmt_int(len(label)))
    low, high = (int(counts.min()), int(counts.max())) if len(counts) else (1, 1)
    m.add("StudyReplicates", str(high) if low == high else f"{low} to {high}")
    m.flag("StudyHasReplicates", high > 1)
    rows = pooled[(pooled["window_origin"] == origin) & (pooled["quantity"] == LABEL_COLUMN)]
    row = rows.iloc[0] if len(rows) else None
    m.add("StudyPooledLabelSdMm", fmt_mm(row["pooled_sd"], 3) if row is not None else "n/a")
    m.add("StudyPooledCells", fmt_int(row["cells"]) if row is not None else "n/a")
    m.add("StudyPooledDf", fmt_int(row["df"]) if row is not None else "n/a")
    m.flag("StudyHasChaosFloor", LABEL_COLUMN in floor)
    m.add("StudyChaosFloorMm", fmt_mm(floor[LABEL_COLUMN], 3) if LABEL_COLUMN in floor else "n/a")


def _mean_with_se(mean: float, se: float, quantity: Quantity, decimals: int) -> str:
    text = tex_number(mean * quantity.scale, decimals)
    return text if se != se else f"{text}\\,$\\pm$\\,{tex_number(se * quantity.scale, decimals)}"


def cells_table(cells: pd.DataFrame, summary: Mapping, origin: str) -> str:
    """Rows per cell: its levels, n, d_pen mean (+- SE with replicates) and sd (mm), the mean
    kinematic contact time (ms) and the mean v_y at T (m/s)."""
    keys = {f["label"]: f["key"] for f in summary["factors"]}
    rows = cells[cells["window_origin"] == origin]
    lines = []
    for cell, part in rows.groupby("cell", sort=False):
        at = part.set_index("quantity")
        label, contact, vy = at.loc[LABEL_COLUMN], at.loc["contact_time_kinematic_s"], at.loc["vy_m_s"]
        levels = [tex_level(label[f"{LEVEL_PREFIX}{name}"], key) for name, key in keys.items()]
        lines.append(" & ".join([*levels, fmt_int(label["n"]), _mean_with_se(label["mean"], label["se"], LABEL_QUANTITY, 2),
                                 fmt_mm(label["sd"]), fmt_ms(contact["mean"]),
                                 tex_number(vy["mean"], 3)]) + r" \\")
    return "\n".join(lines) + "\n"


def cells_header(summary: Mapping) -> str:
    """The column heads of the cells table: one per factor, then the statistics."""
    labels = [tex_escape(f["label"]) for f in summary["factors"]]
    return " & ".join([*labels, "$n$", r"\dpen{}", "sd", "$t_c$", "$v_y$"]) + r" \\"


def cell_differences_table(differences: pd.DataFrame, summary: Mapping, origin: str, window_s: float,
                           early_fraction, late_fraction) -> str:
    """Rows per compared cell and quantity (the label only where no cell has replicates): the
    factor's level against its reference, the cell (its other factors' levels), both means
    (display units), z, the sd ratio and z against the chaos floor."""
    keys = {f["label"]: f["key"] for f in summary["factors"]}
    quantities = cell_quantities(window_s, early_fraction, late_fraction)
    rows = typed_levels(differences[differences["window_origin"] == origin])
    replicated = bool((rows["n"] > 1).any())
    if not replicated:
        rows = rows[rows["quantity"] == LABEL_COLUMN]
    lines = []
    # A rule after each cell's quantities, or (the label only) after each level's cells.
    for _, part in rows.groupby(["factor", "cell" if replicated else "level"], sort=False):
        for row in part.itertuples():
            factor = row.factor
            q = quantities[row.quantity]
            lines.append(" & ".join([
                f"{tex_escape(factor)} {tex_level(row.level, keys[factor])} vs {tex_level(row.reference_level, keys[factor])}",
                ", ".join(f"{tex_escape(label)} {tex_level(getattr(row, LEVEL_PREFIX + label), key)}"
                          for label, key in keys.items() if label != factor),
                f"${q.symbol}$ ({q.unit})", tex_number(row.mean * q.scale, 3),
                tex_number(row.mean_reference * q.scale, 3), tex_number(row.z, 1), tex_number(row.sd_ratio, 2),
                tex_number(row.z_chaos, 1)]) + r" \\")
        lines.append(r"\midrule")
    return "\n".join(lines[:-1]) + "\n"


def twin_macros(m: Macros, twins: pd.DataFrame, origin: str) -> None:
    """The paired difference of the label (drop minus twin), for the prose; flag StudyHasTwins."""
    rows = twins[twins["window_origin"] == origin].set_index("quantity") if not twins.empty else twins
    m.flag("StudyHasTwins", not twins.empty)
    label = rows.loc[LABEL_COLUMN] if not twins.empty else None
    values = {"TwinPairs": fmt_int(label["n"]) if label is not None else "n/a"}
    for name, column in (("Mean", "mean"), ("Low", "low"), ("High", "high"), ("Sd", "sd"), ("ChaosSd", "chaos_sd")):
        values[f"TwinLabel{name}Mm"] = fmt_mm(label[column]) if label is not None else "n/a"
    values["TwinLabelZ"] = tex_number(label["z_chaos"], 1) if label is not None else "n/a"
    for name, value in values.items():
        m.add(f"Study{name}", value)
    m.flag("StudyTwinShiftClear", bool(label is not None and (label["low"] > 0 or label["high"] < 0)))


def twin_score_macros(m: Macros, scores: pd.DataFrame | None, bootstrap: pd.DataFrame | None, origin: str,
                      uncertainty: Mapping) -> None:
    """The models' R^2 on the drops and on their twins (study_comparison.twin_scores), for the
    prose; flag StudyHasTwinScores. scores, bootstrap: None for a study without twins."""
    has = scores is not None and not scores.empty and (scores["window_origin"] == origin).any()
    m.flag("StudyHasTwinScores", bool(has))
    m.add("StudyTwinKfoldRepeats", fmt_int(uncertainty["kfold_repeats"]))
    m.add("StudyTwinKfoldSplits", fmt_int(uncertainty["kfold_splits"]))
    for model, model_macro in (("ridge", "Ridge"), ("random_forest", "Forest")):
        values = {}
        for campaign, macro in (("drop", "Drop"), ("twin", "Twin"), ("drop-twin", "Difference")):
            row = scores[(scores["window_origin"] == origin) & (scores["campaign"] == campaign)
                         & (scores["model"] == model) & (scores["metric"] == "r2")] if has else None
            values[macro] = row.iloc[0] if has and len(row) else None
        boot = bootstrap[(bootstrap["window_origin"] == origin) & (bootstrap["campaign"] == "drop")
                         & (bootstrap["model"] == model) & (bootstrap["metric"] == "r2")] if has else None
        for macro, row in values.items():
            m.add(f"StudyTwin{model_macro}Rsq{macro}", fmt_r2(row["mean"]) if row is not None else "n/a")
        difference = values["Difference"]
        m.add(f"StudyTwin{model_macro}RsqDifferenceLow", fmt_r2(difference["low"]) if difference is not None else "n/a")
        m.add(f"StudyTwin{model_macro}RsqDifferenceHigh", fmt_r2(difference["high"]) if difference is not None else "n/a")
        found = boot is not None and len(boot)
        m.add(f"StudyTwin{model_macro}RsqBootstrapLow", fmt_r2(boot.iloc[0]["low"]) if found else "n/a")
        m.add(f"StudyTwin{model_macro}RsqBootstrapHigh", fmt_r2(boot.iloc[0]["high"]) if found else "n/a")


def twins_table(twins: pd.DataFrame, origin: str, window_s: float, early_fraction, late_fraction) -> str:
    """Rows per quantity: drop minus twin, mean with its bootstrap interval, sd, chaos sd of a
    difference, z; in each quantity's display unit."""
    quantities = cell_quantities(window_s, early_fraction, late_fraction)
    lines = []
    for row in twins[twins["window_origin"] == origin].itertuples():
        q = quantities[row.quantity]
        scaled = [value * q.scale for value in (row.mean, row.low, row.high, row.sd, row.chaos_sd)]
        lines.append(" & ".join([f"${q.symbol}$ ({q.unit})", fmt_int(row.n), tex_number(scaled[0], 3),
                                 f"{tex_number(scaled[1], 3)} to {tex_number(scaled[2], 3)}", tex_number(scaled[3], 3),
                                 tex_number(scaled[4], 3), tex_number(row.z_chaos, 1)]) + r" \\")
    return "\n".join(lines) + "\n"


def levels_table(levels: pd.DataFrame, summary: Mapping, origin: str, skip=()) -> str:
    """Rows: factor, level, n, d_pen mean +- SE and sd (mm), its z against the chaos floor,
    y and vy at T (mean +- SE); `skip`: factor labels left out (the twinned ones)."""
    keys = {f["label"]: f["key"] for f in summary["factors"] if f["label"] not in skip}
    rows = typed_levels(levels[levels["window_origin"] == origin])
    lines = []
    for factor in keys:
        part = rows[rows["factor"] == factor]
        for level in sorted(part["level"].unique()):
            at = part[part["level"] == level].set_index("quantity")
            label, y, vy = at.loc[LABEL_COLUMN], at.loc["y_m"], at.loc["vy_m_s"]
            cells = [tex_escape(factor), tex_level(level, keys[factor]), fmt_int(label["n"]),
                     f"{fmt_mm(label['mean'])}\\,$\\pm$\\,{fmt_mm(label['se'])}", fmt_mm(label["sd"]),
                     tex_number(label["z_chaos"], 1),
                     f"{fmt_mm(y['mean'])}\\,$\\pm$\\,{fmt_mm(y['se'], 3)}",
                     f"{tex_number(vy['mean'], 3)}\\,$\\pm$\\,{tex_number(vy['se'], 3)}"]
            lines.append(" & ".join(cells) + r" \\")
        lines.append(r"\midrule")
    return "\n".join(lines[:-1]) + "\n"


def scores_table(scores: pd.DataFrame, summary: Mapping) -> str:
    """Rows: window origin, protocol, level, model, n train / test, CV R^2, test R^2, MAE, RMSE (mm)."""
    keys = {f["label"]: f["key"] for f in summary["factors"]}
    lines = []
    for origin in WINDOW_ORIGINS:
        part = scores[scores["window_origin"] == origin]
        if part.empty:
            continue
        for row in part.itertuples():
            level = "" if row.protocol == "paper_split" else f"{tex_escape(row.factor)} = {tex_level(row.level, keys[row.factor])}"
            cells = [tex_escape(origin.replace("_", " ")), PROTOCOL_TEXT[row.protocol], level, MODEL_NAMES[row.model],
                     f"{row.n_train}/{row.n_test}", fmt_r2(row.cv_r2_mean), fmt_r2(row.test_r2),
                     fmt_mm(row.test_mae_m), fmt_mm(row.test_rmse_m)]
            lines.append(" & ".join(cells) + r" \\")
        lines.append(r"\midrule")
    return "\n".join(lines[:-1]) + "\n"


def impact_macros(fit: Mapping, exponents: pd.DataFrame, stopping: pd.DataFrame, kd: pd.DataFrame,
                  campaign_kd: Mapping | None) -> Macros:
    """campaign_kd: the campaign's Katsuragi-Durian fit (beyond/kd/fit.json), or None."""
    m = Macros()
    m.add("ImpactDrops", fmt_int(fit["n"]))
    m.add("ImpactReachedFloor", fmt_int(fit["reached_floor"]))
    m.add("ImpactAboveSurface", fmt_int(fit["above_surface"]))
    m.flag("ImpactAnyAboveSurface", fit["above_surface"] > 0)
    m.add("ImpactFloorLimitMm", f"{fit['floor_clearance_limit_m'] * MM_PER_M:g}")
    m.add("ImpactConfidencePercent", f"{fit['confidence'] * 100:g}")
    for part, macro in (("density_ratio", "Density"), ("drop_distance", "Distance")):
        m.add(f"Impact{macro}Exponent", tex_number(fit[f"{part}_exponent"], 2))
        m.add(f"Impact{macro}Low", tex_number(fit[f"{part}_low"], 2))
        m.add(f"Impact{macro}High", tex_number(fit[f"{part}_high"], 2))
        m.add(f"Impact{macro}Law", f"{fit[f'law_{part}_exponent']:.2g}" if part == "density_ratio" else "1/3")
        m.flag(f"Impact{macro}LawInside", fit[f"{part}_low"] <= fit[f"law_{part}_exponent"] <= fit[f"{part}_high"])
    m.add("ImpactFitRsq", fmt_r2(fit["r2"]))
    m.add("ImpactDensityRatioMin", tex_number(fit["density_ratio_min"], 2))
    m.add("ImpactDensityRatioMax", tex_number(fit["density_ratio_max"], 2))
    m.add("ImpactPrefactorMm", tex_number(fit["prefactor_m"] * MM_PER_M, 2))
    per_gap = exponents[exponents["exponent_of"] == "density_ratio"]
    m.add("ImpactDensityExponentMin", tex_number(per_gap["exponent"].min(), 2))
    m.add("ImpactDensityExponentMax", tex_number(per_gap["exponent"].max(), 2))
    m.flag("ImpactDensityExponentFalls", bool(len(per_gap) > 1 and np.all(np.diff(per_gap.sort_values("level")["exponent"]) < 0)))
    per_density = exponents[exponents["exponent_of"] == "drop_distance"]
    m.add("ImpactDistanceExponentMin", tex_number(per_density["exponent"].min(), 2))
    m.add("ImpactDistanceExponentMax", tex_number(per_density["exponent"].max(), 2))
    m.add("ImpactStopRatioMin", tex_number(stopping["stop_ratio_mean"].min(), 1))
    m.add("ImpactStopRatioMax", tex_number(stopping["stop_ratio_mean"].max(), 1))
    m.add("ImpactStopLaw", f"{fit['law_stop_ratio']:g}")
    by_speed = stopping.sort_values("impact_speed_mean_m_s")["stop_ratio_mean"].to_numpy()
    m.flag("ImpactStopRatioRises", bool(len(by_speed) > 1 and np.all(np.diff(by_speed) > 0)))
    m.add("ImpactEllMin", tex_number(kd["ell_m_s2"].min(), 1))
    m.add("ImpactEllMax", tex_number(kd["ell_m_s2"].max(), 1))
    # Height-independent: one value lies inside every gap's interval.
    m.flag("ImpactEllCommon", bool(kd["low"].max() <= kd["high"].min()))
    m.add("ImpactCampaignEll", tex_number(campaign_kd["ell_m_s2"], 1) if campaign_kd else "n/a")
    m.add("ImpactCampaignEllDrops", fmt_int(campaign_kd["n_train"]) if campaign_kd else "n/a")
    return m


def exponents_table(exponents: pd.DataFrame) -> str:
    """Rows: the exponent fitted at one gap (density ratio) or one density (drop distance)."""
    lines = []
    for of, group, unit in (("density_ratio", "gap_m", "mm"), ("drop_distance", "density_kg_m3", "kg/m$^3$")):
        part = exponents[exponents["exponent_of"] == of]
        for row in part.itertuples():
            level = f"{row.level * MM_PER_M:g}" if group == "gap_m" else f"{row.level:g}"
            what = r"$\rho_{\mathrm{intr}}/\rho_{\mathrm{grain}}$" if of == "density_ratio" else "$H$"
            lines.append(" & ".join([what, f"{level}\\,{unit}", fmt_int(row.n), tex_number(row.exponent, 2),
                                     f"{tex_number(row.low, 2)} to {tex_number(row.high, 2)}",
                                     f"{row.law:.2g}" if of == "density_ratio" else "1/3"]) + r" \\")
        lines.append(r"\midrule")
    return "\n".join(lines[:-1]) + "\n"


def stopping_table(stopping: pd.DataFrame, kd: pd.DataFrame) -> str:
    """Rows per gap: n, impact speed, mean t_stop, t_stop v0 / d, and the KD bed constant."""
    lines = []
    merged = stopping.merge(kd, on="gap_m", suffixes=("", "_kd"))
    for row in merged.itertuples():
        lines.append(" & ".join([f"{row.gap_m * MM_PER_M:g}", fmt_int(row.n), tex_number(row.impact_speed_mean_m_s, 2),
                                 fmt_ms(row.stop_time_mean_s, 1),
                                 f"{tex_number(row.stop_ratio_mean, 2)}\\,$\\pm$\\,{tex_number(row.stop_ratio_se, 2)}",
                                 tex_number(row.ell_m_s2, 1), f"{tex_number(row.low, 1)}--{tex_number(row.high, 1)}"]) + r" \\")
    return "\n".join(lines) + "\n"


def study_sections(sections: list[tuple[str, str]], tree: str) -> str:
    """The campaign report's generated/studies.tex: one call per (study, analysis) of
    STUDY_SECTIONS (the commands of the template report/sections/studies.tex), its files found
    from the report's build directory through `tree` (the studies' folder relative to it, e.g.
    ../studies)."""
    lines = ["% Generated by workflow/scripts/tex_studies.py (config report.studies); do not edit."]
    lines += ["\\ReportStudies"] if sections else []
    for name, analysis in sections:  # names are lower-case letters, digits and _ (the study schema)
        section = STUDY_SECTIONS[analysis]
        lines.append(f"\\{section.command}{{{name}}}{{{tree}/{name}/report/generated}}"
                     f"{{{tree}/{name}/{section.figure}}}")
    return "\n".join(lines) + "\n"
