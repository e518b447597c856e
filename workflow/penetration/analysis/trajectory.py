"""The intruder's trajectory: parsing the rows the drop deck writes, and the stored table.

The drop deck writes one row every output interval: step, time, x, y, vx, vy, omega of the
intruder (paper, stage 2). Stored per drop as gzip-compressed CSV: plain text that any tool
reads (zcat, pandas, R) with no extra dependency, ~10x smaller than the raw rows, and written
with a fixed gzip timestamp so that identical trajectories give identical bytes.
"""
from __future__ import annotations

import gzip
import math
from pathlib import Path

import numpy as np
import pandas as pd

from penetration.runtime import MalformedFileError, atomic_path, check_against_record
from penetration.vocabulary import TRAJECTORY_COLUMNS

RAW_HEADER = ["step", "time", "x", "y", "vx", "vy", "omega"]
COLUMNS = [column.name for column in TRAJECTORY_COLUMNS]


def read_raw(path: str | Path, output_interval_s: float) -> pd.DataFrame:
    """Parse the deck's trajectory rows; check header, columns, spacing and values.

    Raises MalformedFileError naming the file and line of the first problem, or naming the file
    and what differs if it is not the file its drop's integrity record lists.
    """
    path = Path(path)
    check_against_record(path)
    text = path.read_text()
    if not text.strip():
        raise MalformedFileError(f"{path}: empty trajectory file")
    rows, line_numbers = [], []
    header_seen = False
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        tokens = stripped.split()
        if not header_seen:
            if tokens != RAW_HEADER:
                raise MalformedFileError(f"{path}:{number}: header {tokens} is not {RAW_HEADER}")
            header_seen = True
            continue
        if len(tokens) != len(RAW_HEADER):
            raise MalformedFileError(
                f"{path}:{number}: {len(tokens)} columns, expected {len(RAW_HEADER)} (truncated row?)")
        try:
            values = [float(t) for t in tokens]
        except ValueError:
            raise MalformedFileError(f"{path}:{number}: non-numeric value in {stripped[:80]!r}") from None
        if not all(math.isfinite(v) for v in values):
            raise MalformedFileError(f"{path}:{number}: NaN or infinite value")
        rows.append(values)
        line_numbers.append(number)
    if len(rows) < 2:
        raise MalformedFileError(f"{path}: fewer than two trajectory rows")
    table = pd.DataFrame(rows, columns=COLUMNS)
    table["step"] = table["step"].astype(np.int64)
    dt_rows = np.diff(table["time_s"].to_numpy())
    bad = np.flatnonzero(~np.isclose(dt_rows, output_interval_s, rtol=1e-6, atol=0))
    if bad.size:
        i = bad[0] + 1
        raise MalformedFileError(
            f"{path}:{line_numbers[i]}: time jumps by {dt_rows[i - 1]:.6g} s, expected one output interval "
            f"of {output_interval_s:.6g} s")
    steps = np.diff(table["step"].to_numpy())
    if (steps != steps[0]).any() or steps[0] <= 0:
        i = int(np.flatnonzero(steps != steps[0])[0]) + 1 if (steps != steps[0]).any() else 1
        raise MalformedFileError(f"{path}:{line_numbers[i]}: steps are not evenly spaced")
    if table["time_s"].iloc[0] != 0.0:
        raise MalformedFileError(f"{path}:{line_numbers[0]}: first row is not at t = 0")
    return table


def write(table: pd.DataFrame, path: str | Path) -> None:
    """Store a trajectory as gzip CSV, losslessly (17 significant digits) and byte-reproducibly."""
    text = table[COLUMNS].to_csv(index=False, float_format="%.17g")
    with atomic_path(path) as tmp:
        # gzip.compress stores neither a file name nor a time stamp in the header.
        tmp.write_bytes(gzip.compress(text.encode(), mtime=0))


def read(path: str | Path) -> pd.DataFrame:
    """Read a stored trajectory (written by `write`)."""
    table = pd.read_csv(path, compression="gzip")
    missing = [c for c in COLUMNS if c not in table.columns]
    if missing or table.empty:
        raise MalformedFileError(f"{path}: not a trajectory table (missing columns {missing} or no rows)")
    return table


def check_against_stop(table: pd.DataFrame, stop: dict, trajectory_path, stop_path,
                       output_interval_s: float) -> None:
    """The trajectory must run as long as the stop record says the drop ran; a shorter one is
    a truncated file, whose lowest row would silently become the label."""
    last_s, ran_s = float(table["time_s"].iloc[-1]), float(stop["physical_time_s"])
    if abs(last_s - ran_s) > 0.5 * output_interval_s:
        raise MalformedFileError(
            f"{trajectory_path}: ends at t = {last_s:.6g} s, but {stop_path} records a drop of "
            f"{ran_s:.6g} s ({stop['blocks_run']} blocks): the file is damaged; rerun this drop")
