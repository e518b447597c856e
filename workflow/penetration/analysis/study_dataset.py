"""A study's dataset: the campaign's tables (analysis/dataset.py) for the drops of one study.

drops.csv    the campaign's drop columns, then vocabulary.STUDY_DROP_COLUMNS and one
             level_<label> column per factor.
features.csv drop_id, density_key, window_origin, window_s and the six features, for both
             origins of vocabulary.WINDOW_ORIGINS: from the release (the paper's definition) and
             from the moment the intruder falls past the reference gap above y_sup (the paper's
             release gap), so that drops from other heights are seen over the same stretch of
             their fall and impact. At the reference gap the two are the same numbers.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from penetration.analysis import dataset
from penetration.vocabulary import FEATURE_COLUMNS, LEVEL_PREFIX, STUDY_DROP_COLUMNS, WINDOW_ORIGINS

# Gaps closer than this to the reference gap are the reference gap (y0 - R - y_sup round-off);
# a release below it by more has no reference window.
_GAP_TOLERANCE_M = 1e-12


def release_gap_m(stop: dict, bed_meta: dict) -> float:
    """Clearance of the intruder's lowest point above y_sup at release, m."""
    return stop["intruder_y0_m"] - stop["intruder_radius_m"] - bed_meta["y_sup_m"]


def window_shift_s(gap_m: float, reference_gap_m: float, g: float) -> float:
    """Free-fall time from release until the lowest point is reference_gap_m above y_sup (s);
    NaN for a release below the reference gap."""
    fall = gap_m - reference_gap_m
    if fall < -_GAP_TOLERANCE_M:
        return math.nan
    # At the reference gap itself (to round-off), the windows are the release's own.
    return 0.0 if fall <= _GAP_TOLERANCE_M else math.sqrt(2 * fall / g)


def shifted_trajectory(traj: pd.DataFrame, shift_s: float, interval_s: float) -> pd.DataFrame:
    """The trajectory seen from t = shift_s: every column interpolated onto shift_s + k interval_s,
    with time_s counted from the shift (no shift: the table itself)."""
    if shift_s == 0:
        return traj
    time = traj["time_s"].to_numpy()
    count = int(math.floor((time[-1] - shift_s) / interval_s + 1e-9)) + 1
    new_time = shift_s + interval_s * np.arange(count)
    shifted = {column: np.interp(new_time, time, traj[column].to_numpy()) for column in traj.columns}
    shifted["time_s"] = new_time - shift_s
    return pd.DataFrame(shifted, columns=traj.columns)


def build(plan_rows: list[dict], trajectories: dict[str, pd.DataFrame], stops: dict[str, dict],
          beds: dict[str, tuple[pd.DataFrame, dict]], config: dict, reference_gap_m: float,
          factors: list[dict]) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    """Tables of a study's drops.

    plan_rows: study.plan_table rows (drop_id, study_key, level_<label>, density_key,
    release_x_offset_m, drop_folder, bed_folder, in_campaign); trajectories and stops by drop
    folder; beds: bed folder -> (grains table, bed metadata). config: the study's config (its
    features, gravity, output interval and capped-drop policy). factors: the study's factors
    (label, key), kept in the summary for the comparison.
    """
    g = config["simulation"]["gravity_m_s2"]
    interval_s = config["simulation"]["output_interval_s"]
    bed_ids = {folder: index for index, folder in enumerate(sorted(beds))}
    level_columns = [column for column in plan_rows[0] if column.startswith(LEVEL_PREFIX)] if plan_rows else []
    drop_rows, window_rows = [], []
    for row in plan_rows:
        folder, bed_folder = row["drop_folder"], row["bed_folder"]
        traj, stop = trajectories[folder], stops[folder]
        grains, bed_meta = beds[bed_folder]
        base = dataset.drop_row(row["drop_id"], row["density_key"], traj, stop, grains, bed_meta, config,
                                bed_id=bed_ids[bed_folder])
        gap = release_gap_m(stop, bed_meta)
        shift = window_shift_s(gap, reference_gap_m, g)
        drop_rows.append(base | {
            "study_key": row["study_key"],
            "release_x_offset_m": row["release_x_offset_m"],
            "release_gap_m": gap,
            "impact_speed_m_s": g * base["contact_time_geometric_s"],
            "window_shift_s": shift,
            "floor_clearance_m": float(traj["y_m"].min()) - stop["intruder_radius_m"],
            "drop_folder": folder,
            "bed_folder": bed_folder,
            "in_campaign": row["in_campaign"],
            "twin_key": row.get("twin_key", ""),
            "twin_only": bool(row.get("twin_only", False)),
        } | {column: row[column] for column in level_columns})
        for origin in WINDOW_ORIGINS:
            if origin == "release":
                seen = traj
            elif math.isnan(shift):
                continue
            else:
                seen = shifted_trajectory(traj, shift, interval_s)
            window_rows += [r | {"window_origin": origin}
                            for r in dataset.feature_rows(row["drop_id"], row["density_key"], seen, config)]
    columns = [*dataset.DROP_COLUMNS, *(c.name for c in STUDY_DROP_COLUMNS), *level_columns]
    drops = pd.DataFrame(drop_rows, columns=columns)
    features = pd.DataFrame(window_rows, columns=["drop_id", "density_key", "window_origin", "window_s", *FEATURE_COLUMNS])
    summary = {
        "drops": int(len(drops)),
        "in_campaign": int(drops["in_campaign"].sum()),
        "beds": int(drops["bed_id"].nunique()),
        "capped_drops": int((drops["stop_reason"] == "capped").sum()),
        "excluded_drops": int((~drops["included"]).sum()),
        "factors": [{"label": f["label"], "key": f["key"]} for f in factors],
        "reference_gap_m": reference_gap_m,
        "without_reference_window": int(drops["window_shift_s"].isna().sum()),
        "windows_s": sorted(features["window_s"].unique().tolist()),
    }
    return drops, features, summary
