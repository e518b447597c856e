"""The generated TeX of a study's engine comparison (report/studies/engine_comparison.tex):
macros and flags (names: Engines..., letters only) and the bodies of its three tables.

The cells are named in macros by their role: Reference (LIGGGHTS on its bed), Imported (LAMMPS
on that bed brought into LAMMPS: only the engine differs), OwnBed (LAMMPS on a bed LAMMPS
settled: the engine and the bed differ) and Exported (LIGGGHTS on LAMMPS's bed brought into
LIGGGHTS: only the bed differs). A contrast (engine_comparison.contrasts) is named by its cell,
and OwnBedEngine is LAMMPS against LIGGGHTS on LAMMPS's bed (the engine alone, on that bed).
"""
from __future__ import annotations

from typing import Mapping

import pandas as pd

from penetration.learning import engine_comparison as ec
from penetration.publish.engine_figures import cell_text
from penetration.publish.report import Macros, fmt_int, fmt_mm, fmt_ms, fmt_r2, tex_escape, tex_number
from penetration.vocabulary import LABEL_COLUMN, MODEL_NAMES

REFERENCE, IMPORTED, EXPORTED, OWN_BED = ec.REFERENCE, ("lammps", "liggghts"), ("liggghts", "lammps"), ("lammps", "lammps")
ROLES = {REFERENCE: "Reference", IMPORTED: "Imported", EXPORTED: "Exported", OWN_BED: "OwnBed"}
CONTRASTS = {(IMPORTED, REFERENCE): "Imported", (EXPORTED, REFERENCE): "Exported", (OWN_BED, REFERENCE): "OwnBed",
             (OWN_BED, EXPORTED): "OwnBedEngine"}
MODEL_MACROS = {"ridge": "Ridge", "random_forest": "Forest"}
Z_LIMIT = 2.0  # a paired mean difference is resolved when |z| exceeds it


def engine_macros(summary: Mapping, pairs: pd.DataFrame, transfer: pd.DataFrame, bootstrap: pd.DataFrame,
                  costs: pd.DataFrame, quantities: Mapping) -> Macros:
    """quantities: column -> Quantity of every quantity in pairs (study_report.cell_quantities)."""
    m = Macros()
    beds = summary["beds"]
    reference_bed, imported_bed, exported_bed, own_bed = (beds.get(ec.cell_name(*cell)) for cell in ROLES)
    m.add("EnginesPairs", fmt_int(summary["paired_densities"]))
    m.add("EnginesReplicateDensities", ", ".join(f"{float(k):g}" for k in summary["replicate_densities"]))
    m.add("EnginesLiggghtsVersion", tex_escape(summary["engine_versions"].get("liggghts", "n/a")))
    m.add("EnginesLammpsVersion", tex_escape(summary["engine_versions"].get("lammps", "n/a")))
    m.add("EnginesCampaignTrainDrops", fmt_int(summary["campaign_training_drops"]))
    for role, bed in (("Imported", imported_bed), ("Exported", exported_bed), ("OwnBed", own_bed)):
        m.flag(f"EnginesHas{role}", bed is not None)
    m.add("EnginesReferenceYsupMm", fmt_mm(reference_bed["y_sup_m"], 3))
    m.add("EnginesReferencePacking", tex_number(reference_bed["packing_fraction"], 3))
    for role, bed in (("Import", imported_bed), ("Export", exported_bed)):
        m.add(f"Engines{role}ShiftUm", tex_number(bed["max_grain_displacement_m"] * 1e6, 0) if bed else "n/a")
        m.add(f"Engines{role}SurfaceShiftUm",
              tex_number((bed["y_sup_m"] - bed["imported_y_sup_m"]) * 1e6, 2) if bed else "n/a")
    m.add("EnginesOwnBedYsupMm", fmt_mm(own_bed["y_sup_m"], 3) if own_bed else "n/a")
    m.add("EnginesOwnBedPacking", tex_number(own_bed["packing_fraction"], 3) if own_bed else "n/a")
    m.add("EnginesOwnBedSurfaceDifferenceMm",
          fmt_mm(own_bed["y_sup_m"] - reference_bed["y_sup_m"], 2) if own_bed else "n/a")
    for (cell, against), role in CONTRASTS.items():
        rows = pairs[(pairs["engine"] == cell[0]) & (pairs["settled_by"] == cell[1])
                     & (pairs["against_engine"] == against[0]) & (pairs["against_settled_by"] == against[1])]
        rows = rows.set_index("quantity")
        has = LABEL_COLUMN in rows.index
        label = rows.loc[LABEL_COLUMN] if has else None
        m.add(f"Engines{role}LabelMeanMm", fmt_mm(label["mean_difference"], 2) if has else "n/a")
        m.add(f"Engines{role}LabelSeMm", fmt_mm(label["se"], 2) if has else "n/a")
        m.add(f"Engines{role}LabelZ", tex_number(label["z"], 1) if has else "n/a")
        m.add(f"Engines{role}LabelSdMm", fmt_mm(label["sd_difference"], 2) if has else "n/a")
        m.add(f"Engines{role}LabelChaosSdMm", fmt_mm(label["chaos_sd_difference"], 2) if has else "n/a")
        m.add(f"Engines{role}LabelSdRatio", tex_number(label["sd_ratio"], 2) if has else "n/a")
        m.add(f"Engines{role}LabelPercent",
              tex_number(100 * label["mean_difference"] / label["mean_reference"], 1) if has else "n/a")
        m.flag(f"Engines{role}LabelResolved", bool(has and abs(label["z"]) > Z_LIMIT))
        contact = rows.loc["contact_time_kinematic_s"] if "contact_time_kinematic_s" in rows.index else None
        m.add(f"Engines{role}ContactShiftMs", fmt_ms(abs(contact["mean_difference"]), 1) if contact is not None else "n/a")
        m.flag(f"Engines{role}ContactEarlier", bool(contact is not None and contact["mean_difference"] < 0))
        resolved = [q for q, row in rows.iterrows() if q != LABEL_COLUMN and abs(row["z"]) > Z_LIMIT]
        m.add(f"Engines{role}Resolved", ", ".join(f"${quantities[q].symbol}$" for q in resolved) or "none")
        m.flag(f"Engines{role}AnyResolved", bool(resolved))
    campaign = transfer[transfer["train_set"] == ec.CAMPAIGN_SET]
    for model, model_macro in MODEL_MACROS.items():
        for cell, role in ROLES.items():
            row = campaign[(campaign["model"] == model) & (campaign["test_engine"] == cell[0])
                           & (campaign["test_settled_by"] == cell[1])]
            m.add(f"Engines{model_macro}Rsq{role}", fmt_r2(float(row["r2"].iloc[0])) if len(row) else "n/a")
            m.add(f"Engines{model_macro}Mae{role}Mm", fmt_mm(float(row["mae_m"].iloc[0])) if len(row) else "n/a")
            if role == "Reference":
                continue
            interval = bootstrap[(bootstrap["model"] == model) & (bootstrap["test_engine"] == cell[0])
                                 & (bootstrap["test_settled_by"] == cell[1]) & (bootstrap["metric"] == "r2")]
            has = len(interval) == 1
            m.add(f"Engines{model_macro}Rsq{role}Low", fmt_r2(float(interval["low"].iloc[0])) if has else "n/a")
            m.add(f"Engines{model_macro}Rsq{role}High", fmt_r2(float(interval["high"].iloc[0])) if has else "n/a")
            m.flag(f"Engines{model_macro}Rsq{role}Lower", bool(has and interval["high"].iloc[0] < 0))
    m.add("EnginesConfidencePercent", f"{float(bootstrap['confidence'].iloc[0]) * 100:g}" if len(bootstrap) else "n/a")
    by_cell = {(r.engine, r.settled_by): r for r in costs.itertuples()}
    for cell, role in ROLES.items():
        row = by_cell.get(cell)
        m.add(f"Engines{role}CpuS", tex_number(row.cpu_s_mean, 0) if row else "n/a")
        m.add(f"Engines{role}StepMs", tex_number(row.cpu_per_step_ms, 3) if row else "n/a")
        m.add(f"Engines{role}CpuRatio", tex_number(row.cpu_per_drop_ratio, 2) if row else "n/a")
    return m


def pairs_table(pairs: pd.DataFrame, quantities: Mapping) -> str:
    """Rows per contrast and quantity: the mean of the cell compared with, mean difference +- se,
    z, sd of the differences, chaos sd of a difference, their ratio (display units)."""
    lines = []
    keys = ["engine", "settled_by", "against_engine", "against_settled_by"]
    for (engine, settled_by, against_engine, against_settled_by), part in pairs.groupby(keys, sort=False):
        contrast = f"{cell_text(engine, settled_by)} $-$ {cell_text(against_engine, against_settled_by)}"
        for k, row in enumerate(part.itertuples()):
            q = quantities[row.quantity]
            decimals = 2 if q.unit in ("mm", "ms") else 3
            cells = [contrast if k == 0 else "", f"${q.symbol}$ ({q.unit})",
                     tex_number(row.mean_reference * q.scale, decimals),
                     f"{tex_number(row.mean_difference * q.scale, decimals)}\\,$\\pm$\\,{tex_number(row.se * q.scale, decimals)}",
                     tex_number(row.z, 1), tex_number(row.sd_difference * q.scale, decimals),
                     tex_number(row.chaos_sd_difference * q.scale, decimals), tex_number(row.sd_ratio, 2)]
            lines.append(" & ".join(cells) + r" \\")
        lines.append(r"\midrule")
    return "\n".join(lines[:-1]) + "\n"


def _set_text(name: str) -> str:
    if name == ec.CAMPAIGN_SET:
        return "campaign"
    engine, _, settled_by = name.partition("_on_")
    return cell_text(engine, settled_by)


def transfer_table(transfer: pd.DataFrame) -> str:
    """Rows per model, training set and test cell: n train, R^2, MAE and bias (mm); a cell
    tested on itself is out of fold (marked)."""
    lines = []
    for model, part in transfer.groupby("model", sort=False):
        for row in part.itertuples():
            tested = cell_text(row.test_engine, row.test_settled_by) + (" (out of fold)" if row.out_of_fold else "")
            lines.append(" & ".join([MODEL_NAMES[model], _set_text(row.train_set), tested, fmt_int(row.n_train),
                                     fmt_r2(row.r2), fmt_mm(row.mae_m), fmt_mm(row.bias_m)]) + r" \\")
        lines.append(r"\midrule")
    return "\n".join(lines[:-1]) + "\n"


def costs_table(costs: pd.DataFrame) -> str:
    """Rows per cell: drops, CPU s per drop (mean, range), steps, ms per step, ratio."""
    lines = []
    for row in costs.itertuples():
        lines.append(" & ".join([cell_text(row.engine, row.settled_by), fmt_int(row.n), tex_number(row.cpu_s_mean, 0),
                                 f"{tex_number(row.cpu_s_min, 0)}--{tex_number(row.cpu_s_max, 0)}",
                                 fmt_int(row.steps_mean), tex_number(row.cpu_per_step_ms, 3),
                                 tex_number(row.cpu_per_step_ratio, 2)]) + r" \\")
    return "\n".join(lines) + "\n"

