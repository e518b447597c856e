"""Helpers shared by the thin scripts in workflow/scripts/: logging, atomic writes, the readers
of JSON and CSV artifacts, which name the file (and line) of any parse error, and the integrity
records of the simulation jobs, which those readers check.

An integrity record (integrity.json) sits beside the outputs of one settle or drop job and is
written last: the sha256 and size of every output, and facts a consumer can check without
reading the files (the trajectory's row count and last time, the bed's grain count). Any file
read through `read_json`, `read_csv` or `check_against_record` whose folder holds a record that
lists it is checked against it, so a changed, truncated or swapped output fails naming the file
and what differs instead of flowing into the dataset.
"""
from __future__ import annotations

import contextlib
import errno
import hashlib
import json
import logging
import os
import sys
import tempfile
from pathlib import Path
from typing import Iterator

from penetration.release import VERSION


class MalformedFileError(ValueError):
    """An artifact that is missing, empty, truncated or not in the expected layout; the message
    names the file, and the line where the format has one."""


@contextlib.contextmanager
def logged(log_path: str | os.PathLike | None) -> Iterator[logging.Logger]:
    """Send logging and stderr of a script to its Snakemake log file."""
    logger = logging.getLogger("penetration")
    if log_path is None:
        yield logger
        return
    Path(log_path).parent.mkdir(parents=True, exist_ok=True)
    with open(log_path, "w") as stream:
        handler = logging.StreamHandler(stream)
        handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(message)s"))
        logger.addHandler(handler)
        logger.setLevel(logging.INFO)
        old_stderr = sys.stderr
        sys.stderr = stream
        try:
            yield logger
        except (MalformedFileError, FileNotFoundError) as error:
            # Bad or missing data: one line that names the file, in the log and on the terminal.
            logger.error("%s", error)
            print(f"error: {error}", file=old_stderr)
            raise SystemExit(1) from None
        except OSError as error:
            if error.errno != errno.ENOSPC:
                logger.exception("failed")
                raise
            logger.error("no space left on device: %s", error.filename or log_path)
            print(f"error: no space left on device: {error.filename or log_path}", file=old_stderr)
            raise SystemExit(1) from None
        except Exception:
            logger.exception("failed")
            raise
        finally:
            sys.stderr = old_stderr
            logger.removeHandler(handler)


@contextlib.contextmanager
def atomic_path(final: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside `final`; rename it to `final` only if the block succeeds.

    An interrupted or failed write therefore never leaves a file that looks complete.
    """
    final = Path(final)
    final.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{final.name}.", suffix=".tmp", dir=final.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        # mkstemp creates 0600; artifacts are ordinary files readable like any other output.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp_path, 0o666 & ~umask)
        os.replace(tmp_path, final)
    finally:
        if tmp_path.exists():
            tmp_path.unlink()


def write_json(path: str | os.PathLike, data: dict) -> None:
    """Write `data` as indented JSON atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")


def _parse_json(path: str | os.PathLike) -> dict:
    text = Path(path).read_text()
    try:
        return json.loads(text)
    except json.JSONDecodeError as error:
        what = "empty" if not text.strip() else f"line {error.lineno} column {error.colno}: {error.msg}"
        raise MalformedFileError(f"{path}: not valid JSON ({what})") from None


def read_json(path: str | os.PathLike) -> dict:
    """A JSON artifact, checked against its folder's integrity record if it has one;
    MalformedFileError naming the file, line and column if it does not parse."""
    check_against_record(path)
    return _parse_json(path)


def read_csv(path: str | os.PathLike, **options):
    """A CSV artifact as a DataFrame, checked against its folder's integrity record if it has
    one; MalformedFileError naming the file if it does not parse."""
    import pandas as pd  # only the readers of tables need it

    check_against_record(path)
    try:
        return pd.read_csv(path, **options)
    except pd.errors.EmptyDataError:
        raise MalformedFileError(f"{path}: empty, no header") from None
    except (pd.errors.ParserError, UnicodeDecodeError, ValueError) as error:
        raise MalformedFileError(f"{path}: not a valid table ({str(error).strip()})") from None


RECORD_NAME = "integrity.json"
# A record whose files were found changed is set aside under this name while the plan is built,
# so that Snakemake sees the job's record missing and runs the job again (rules/common.smk).
SET_ASIDE_RECORD_NAME = RECORD_NAME + ".damaged"
RECORD_FORMAT = 1


class IntegrityError(MalformedFileError):
    """An output that differs from the integrity record written when its job finished."""


def file_entry(path: str | os.PathLike) -> dict[str, object]:
    """sha256 and size of one file, as an integrity record lists it."""
    digest = hashlib.sha256()
    with open(path, "rb") as stream:
        for chunk in iter(lambda: stream.read(1 << 20), b""):
            digest.update(chunk)
    return {"sha256": digest.hexdigest(), "size_bytes": Path(path).stat().st_size}


def write_record(folder: str | os.PathLike, names: list[str], facts: dict, written_by: str) -> dict:
    """Write the integrity record of the files `names` in `folder` (after them: last).

    facts: what consumers check besides the bytes (e.g. trajectory_rows); written_by: the job
    or tool that wrote the record ("drop job", "records tool, from the files on disk"), and
    the workflow's version that wrote it (records from before 1.0.0 have none).
    """
    folder = Path(folder)
    record = {"record_format": RECORD_FORMAT, "written_by": written_by, "workflow_version": VERSION,
              "files": {name: file_entry(folder / name) for name in sorted(names)}, **facts}
    write_json(folder / RECORD_NAME, record)
    return record


def record_path(folder: str | os.PathLike) -> Path | None:
    """The integrity record of `folder` (set aside or not), None if it has none."""
    for name in (RECORD_NAME, SET_ASIDE_RECORD_NAME):
        if (Path(folder) / name).exists():
            return Path(folder) / name
    return None


def read_record(folder: str | os.PathLike) -> dict | None:
    """The integrity record of `folder` (set aside or not), None if it has none;
    MalformedFileError if it is damaged."""
    path = record_path(folder)
    if path is None:
        return None
    record = _parse_json(path)
    files = record.get("files") if isinstance(record, dict) else None
    if not isinstance(files, dict) or not all(
            isinstance(entry, dict) and {"sha256", "size_bytes"} <= set(entry) for entry in files.values()):
        raise MalformedFileError(f"{path}: not an integrity record (no sha256 and size for each file)")
    return record


def entry_difference(path: Path, entry: dict) -> str | None:
    """How the file at `path` differs from its record entry, or None if it matches."""
    if not path.exists():
        return "missing"
    size = path.stat().st_size
    if size != entry["size_bytes"]:
        return f"{size} bytes, the record says {entry['size_bytes']}"
    actual = file_entry(path)["sha256"]
    if actual != entry["sha256"]:
        return f"sha256 {actual[:12]}..., the record says {entry['sha256'][:12]}... (same size)"
    return None


def record_differences(folder: str | os.PathLike) -> list[str]:
    """Every way the files of `folder` differ from its integrity record, each naming the file;
    [] when they all match. A folder without a record has nothing to differ from."""
    folder = Path(folder)
    try:
        record = read_record(folder)
    except MalformedFileError as error:
        return [str(error)]
    if record is None:
        return []
    differences = []
    for name, entry in record["files"].items():
        what = entry_difference(folder / name, entry)
        if what:
            differences.append(f"{folder / name}: {what}")
    return differences


def check_against_record(path: str | os.PathLike) -> None:
    """Raise IntegrityError naming `path` if it differs from its folder's integrity record.

    A file in a folder without a record, or not listed in it, is not checked.
    """
    path = Path(path)
    record_file = record_path(path.parent)
    if record_file is None or path.name in (RECORD_NAME, SET_ASIDE_RECORD_NAME):
        return
    entry = read_record(path.parent)["files"].get(path.name)
    what = entry and entry_difference(path, entry)
    if what:
        raise IntegrityError(f"{path}: differs from its integrity record {record_file} ({what}); "
                             f"the file was changed after its job finished: rerun that job")
