"""`make dist`: the release as one archive, the same bytes for the same inputs.

It holds the campaign's data package (dataset and trajectories), each study's, the report, the
configurations with their schemas, the integrity records of the bed and the drops, the licence,
citation and changelog, a README for a reader who has only the archive, and SHA256SUMS. Before
anything is written, every data package's files are checked against the sha256 it records: an
archive never carries a dataset that differs from its description.

Reproducible: entries sorted by name, every time the release date, owner root/root, modes 644
and 755, gzip with no name and no time stamp.
"""
from __future__ import annotations

import calendar
import gzip
import hashlib
import io
import json
import string
import tarfile
import time
from dataclasses import dataclass
from pathlib import Path

from penetration.publish.data_package import PACKAGE_FILE
from penetration.release import RELEASED, VERSION
from penetration.runtime import atomic_path, entry_difference

ARCHIVE_NAME = f"penetration-workflow-{VERSION}"
README_TEMPLATE = Path("report") / "archive" / "README.md"
TOP_FILES = ("LICENSE", "CITATION.cff", "CHANGELOG.md")
CONFIG_GLOBS = ("config.yaml", "config/*.yaml", "studies/*.yaml")
SCHEMA_GLOB = "workflow/schemas/*.yaml"


class DistributionError(ValueError):
    pass


@dataclass(frozen=True)
class Member:
    """One file of the archive: its name inside the archive (under ARCHIVE_NAME/) and its bytes."""

    name: str
    data: bytes


def release_mtime() -> int:
    return calendar.timegm(time.strptime(RELEASED, "%Y-%m-%d"))


def package_files(package_path: Path) -> list[Path]:
    """The data package and every file it describes, after checking them against its sha256."""
    described = json.loads(package_path.read_text())
    root = package_path.parent
    files = [package_path]
    for resource in described["resources"]:
        path = root / resource["path"]
        described_entry = {"sha256": resource["hash"].removeprefix("sha256:"), "size_bytes": resource["bytes"]}
        difference = entry_difference(path, described_entry)
        if difference:
            raise DistributionError(f"{path}: differs from its data package {package_path}: {difference} "
                                    "(rerun the workflow so that the package describes the data)")
        files.append(path)
    return files


def result_files(results: Path) -> list[Path]:
    """The results the archive carries (paths under the results folder)."""
    campaign = results / PACKAGE_FILE
    if not campaign.is_file():
        raise DistributionError(f"{campaign}: no data package (run the workflow first: make)")
    files = package_files(campaign)
    for study_package in sorted((results / "studies").glob(f"*/{PACKAGE_FILE}")):
        files += package_files(study_package)
    report = results / "report" / "report.pdf"
    if not report.is_file():
        raise DistributionError(f"{report}: no report (make report)")
    files.append(report)
    bed_record = results / "bed" / "integrity.json"
    drop_records = sorted((results / "drops").glob("rho_*/integrity.json"))
    if not bed_record.is_file() or not drop_records:
        raise DistributionError(f"{results}: the bed's or the drops' integrity records are missing (make records)")
    return [*files, bed_record, *drop_records]


def readme(repo: Path, drops: int) -> bytes:
    """The archive's README: the template report/archive/README.md with the version filled in."""
    text = string.Template((repo / README_TEMPLATE).read_text()).substitute(
        version=VERSION, released=RELEASED, drops=drops)
    return text.encode()


def members(repo: str | Path, results: str | Path) -> list[Member]:
    """Every file of the archive, README and SHA256SUMS included, sorted by name."""
    repo, results = Path(repo), Path(results)
    found: dict[str, Path] = {}
    for name in TOP_FILES:
        found[name] = repo / name
    for pattern in CONFIG_GLOBS:
        for path in sorted(repo.glob(pattern)):
            found[str(path.relative_to(repo))] = path
    for path in sorted(repo.glob(SCHEMA_GLOB)):
        found[f"schemas/{path.name}"] = path
    for path in result_files(results):
        found[f"results/{path.relative_to(results).as_posix()}"] = path
    for name, path in found.items():
        if not path.is_file():
            raise DistributionError(f"{path}: missing (the archive's {name})")
    drops = sum(name.startswith("results/trajectories/") for name in found)
    built = {name: path.read_bytes() for name, path in found.items()}
    built["README.md"] = readme(repo, drops)
    sums = "".join(f"{hashlib.sha256(data).hexdigest()}  {name}\n" for name, data in sorted(built.items()))
    built["SHA256SUMS"] = sums.encode()
    return [Member(name, built[name]) for name in sorted(built)]


def write(path: str | Path, entries: list[Member]) -> dict:
    """The .tar.gz of the entries under ARCHIVE_NAME/; returns its sha256, size and file count."""
    mtime = release_mtime()
    buffer = io.BytesIO()
    with gzip.GzipFile(filename="", mode="wb", fileobj=buffer, compresslevel=9, mtime=0) as zipped:
        with tarfile.open(fileobj=zipped, mode="w", format=tarfile.GNU_FORMAT) as tar:
            directories = sorted({str(p) for e in entries for p in Path(e.name).parents if str(p) != "."})
            for directory in ["", *directories]:
                info = tarfile.TarInfo(f"{ARCHIVE_NAME}/{directory}".rstrip("/"))
                info.type, info.mode, info.mtime = tarfile.DIRTYPE, 0o755, mtime
                tar.addfile(info)
            for entry in entries:
                info = tarfile.TarInfo(f"{ARCHIVE_NAME}/{entry.name}")
                info.size, info.mode, info.mtime = len(entry.data), 0o644, mtime
                tar.addfile(info, io.BytesIO(entry.data))
    data = buffer.getvalue()
    with atomic_path(path) as out:
        Path(out).write_bytes(data)
    return {"path": str(path), "sha256": hashlib.sha256(data).hexdigest(), "size_bytes": len(data),
            "files": len(entries)}
