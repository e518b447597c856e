"""Readers for the text files LIGGGHTS writes: custom dumps (bed snapshots) and the log.

Each reader checks what it reads and names the file and line of anything malformed, because a
truncated file from a killed run must never pass for a complete one.
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd

from penetration.runtime import MalformedFileError


def read_dump_frames(path: str | Path) -> list[tuple[int, pd.DataFrame]]:
    """All frames of a `dump custom` / `write_dump custom` file as (timestep, table).

    Column names are those of the ITEM: ATOMS line (e.g. id type x y radius).
    """
    path = Path(path)
    lines = path.read_text().splitlines()
    if not lines:
        raise MalformedFileError(f"{path}: empty dump file")
    frames = []
    i = 0
    while i < len(lines):
        if lines[i].strip() != "ITEM: TIMESTEP":
            raise MalformedFileError(f"{path}:{i + 1}: expected 'ITEM: TIMESTEP', found {lines[i][:60]!r}")
        try:
            step = int(lines[i + 1])
            assert lines[i + 2].startswith("ITEM: NUMBER OF ATOMS")
            count = int(lines[i + 3])
            assert lines[i + 4].startswith("ITEM: BOX BOUNDS")
            header = lines[i + 8]
            assert header.startswith("ITEM: ATOMS")
        except (IndexError, ValueError, AssertionError):
            raise MalformedFileError(f"{path}:{i + 1}: truncated or malformed frame header") from None
        columns = header.split()[2:]
        body = lines[i + 9 : i + 9 + count]
        if len(body) != count:
            raise MalformedFileError(
                f"{path}:{i + 10}: frame at step {step} announces {count} atoms but has {len(body)} rows"
            )
        try:
            values = np.array([row.split() for row in body], dtype=float)
        except ValueError:
            raise MalformedFileError(f"{path}:{i + 10}: non-numeric or ragged atom rows in frame at step {step}") from None
        if values.shape != (count, len(columns)):
            raise MalformedFileError(f"{path}:{i + 10}: expected {len(columns)} columns per atom row")
        if not np.isfinite(values).all():
            raise MalformedFileError(f"{path}:{i + 10}: NaN or infinite value in frame at step {step}")
        table = pd.DataFrame(values, columns=columns)
        for col in ("id", "type"):
            if col in table:
                table[col] = table[col].astype(int)
        frames.append((step, table))
        i += 9 + count
    return frames


_FRAME_START = "ITEM: TIMESTEP"


def frame_steps(text: str, path: str | Path) -> list[int]:
    """The time steps of the frames of a dump's text (custom or local), in file order."""
    lines = text.splitlines()
    steps = [int(lines[i + 1]) for i, line in enumerate(lines[:-1]) if line == _FRAME_START]
    if not steps:
        raise MalformedFileError(f"{path}: no frame in the dump")
    return steps


def read_frames(path: str | Path) -> list[tuple[int, list[str], np.ndarray]]:
    """The frames of a `dump custom` or `dump local` file as (timestep, column names, values);
    faster than read_dump_frames on long dumps (the visual dump), with the same checks."""
    path = Path(path)
    lines = Path(path).read_text().splitlines()
    frames, i = [], 0
    while i < len(lines):
        try:
            assert lines[i] == _FRAME_START
            step, count = int(lines[i + 1]), int(lines[i + 3])
            assert lines[i + 2].startswith("ITEM: NUMBER OF")
            header = lines[i + 8]
            assert header.startswith(("ITEM: ATOMS", "ITEM: ENTRIES"))
        except (IndexError, ValueError, AssertionError):
            raise MalformedFileError(f"{path}:{i + 1}: truncated or malformed frame header") from None
        columns = header.split()[2:]
        body = lines[i + 9: i + 9 + count]
        values = np.array(" ".join(body).split(), dtype=float) if count else np.empty(0)
        if len(body) != count or values.size != count * len(columns):
            raise MalformedFileError(f"{path}:{i + 10}: frame at step {step} is not {count} rows of "
                                     f"{len(columns)} numbers (truncated?)")
        if not np.isfinite(values).all():
            raise MalformedFileError(f"{path}:{i + 10}: NaN or infinite value in frame at step {step}")
        frames.append((step, columns, values.reshape(count, len(columns))))
        i += 9 + count
    if not frames:
        raise MalformedFileError(f"{path}: empty dump file")
    return frames


def snapshot_table(frame: pd.DataFrame) -> pd.DataFrame:
    """A dump frame as the project's snapshot table: id, type, x_m, y_m, radius_m."""
    table = frame.rename(columns={"x": "x_m", "y": "y_m", "radius": "radius_m"})
    return table[["id", "type", "x_m", "y_m", "radius_m"]].sort_values("id").reset_index(drop=True)


_MARKER = re.compile(r"^(SETTLE_\w+|DROP_\w+)\b(.*)$")


def markers(log_text: str) -> list[tuple[str, dict[str, str]]]:
    """Lines the decks print on purpose (SETTLE_*, DROP_*), as (name, {key: value}).

    The decks print `NAME key value key value ...`; echoed input lines (which start with
    `print`) are not matched.
    """
    found = []
    for line in log_text.splitlines():
        match = _MARKER.match(line.strip())
        if not match:
            continue
        tokens = match.group(2).split()
        fields = {}
        # "DROP_BLOCK 3 of 60 t ..." has a leading bare value: keep it under "value".
        if len(tokens) % 2 == 1:
            fields["value"] = tokens.pop(0)
        fields.update(dict(zip(tokens[0::2], tokens[1::2])))
        found.append((match.group(1), fields))
    return found


def thermo_tables(log_text: str) -> list[pd.DataFrame]:
    """The thermo output blocks of a LIGGGHTS log (one per `run`)."""
    tables = []
    header = None
    rows: list[list[float]] = []
    for line in log_text.splitlines():
        tokens = line.split()
        if tokens[:1] == ["Step"]:
            header, rows = tokens, []
            continue
        if header is None:
            continue
        if line.startswith("Loop time"):
            if rows:
                tables.append(pd.DataFrame(rows, columns=header))
            header = None
            continue
        try:
            values = [float(t) for t in tokens]
        except ValueError:
            continue  # INFO lines interleaved with thermo rows
        if len(values) == len(header):
            rows.append(values)
    return tables


def liggghts_version(log_text: str) -> str:
    """The version line LIGGGHTS prints first, e.g. 'LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0, ...)'."""
    for line in log_text.splitlines():
        if line.startswith("LIGGGHTS"):
            return line.strip()
    return "unknown"


def last_error(text: str) -> str | None:
    """The last ERROR line of a log or screen output, or None."""
    errors = [line.strip() for line in text.splitlines() if line.lstrip().startswith("ERROR")]
    return errors[-1] if errors else None
