"""The release: licence, citation, version, changelog, data packages and the reproducible archive."""
import copy
import hashlib
import json
import os
import subprocess
import sys
import tarfile
from pathlib import Path

import jsonschema
import pandas as pd
import pytest
import yaml

from penetration import vocabulary
from penetration.operations import distribution
from penetration.publish import data_package
from penetration.release import RELEASED, VERSION

REPO = Path(__file__).resolve().parents[1]
RESULTS = REPO / "results"
CFF_SCHEMA = Path(__file__).parent / "data" / "citation-file-format-1.2.0.schema.json"
FRICTIONLESS = Path(sys.executable).parent / "frictionless"


def cff_errors(citation: dict) -> list[str]:
    schema = json.loads(CFF_SCHEMA.read_text())
    validator = jsonschema.Draft7Validator(schema, format_checker=jsonschema.FormatChecker())
    return [f"{error.json_path}: {error.message}" for error in validator.iter_errors(citation)]


def frictionless_validate(path: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(FRICTIONLESS), "validate", str(path)], capture_output=True, text=True)


# ------------------------------------------------------------------------ licence and citation


@pytest.mark.unit
def test_citation_cff_is_valid_cff_1_2_0_and_names_this_version_and_the_paper():
    citation = yaml.safe_load((REPO / "CITATION.cff").read_text())
    assert cff_errors(citation) == []
    assert citation["version"] == VERSION and citation["date-released"] == RELEASED
    assert citation["license"] == "MIT" and (REPO / "LICENSE").read_text().startswith("MIT License")
    assert "maximum penetration of a circular intruder" in citation["preferred-citation"]["title"]
    # The check can fail: a citation without authors, or with a date that is no date, is refused.
    broken = copy.deepcopy(citation)
    del broken["authors"]
    assert any("'authors' is a required property" in error for error in cff_errors(broken))
    broken = dict(citation, **{"date-released": "22 December"})
    assert cff_errors(broken)


@pytest.mark.unit
def test_the_changelog_starts_with_this_version_and_its_date():
    headings = [line for line in (REPO / "CHANGELOG.md").read_text().splitlines() if line.startswith("## ")]
    assert headings and headings[0] == f"## {VERSION} ({RELEASED})"


# ------------------------------------------------------------------------------ data packages


def _tiny_dataset(root: Path) -> None:
    """Two drops and their features at one window, with the vocabulary's columns."""
    (root / "dataset").mkdir(parents=True)
    drops = pd.DataFrame([
        dict(drop_id=i, density_key=key, density_kg_m3=float(key), bed_id=0, bed_y_sup_m=0.107,
             penetration_depth_m=depth, time_of_max_penetration_s=0.2, stop_reason="slowed", blocks_run=4,
             last_block_mean_speed_m_s=0.001, contact_time_geometric_s=0.0277, contact_time_kinematic_s=0.028,
             wall_time_s=60.0, included=True)
        for i, (key, depth) in enumerate([("10.500", 0.011), ("40.250", 0.045)])])
    assert list(drops.columns) == [c.name for c in vocabulary.DROP_COLUMNS]
    drops.to_csv(root / "dataset" / "drops.csv", index=False)
    features = pd.DataFrame([dict(drop_id=i, density_key=key, window_s=0.05,
                                  **{column: -0.1 * (i + 1) for column in vocabulary.FEATURE_COLUMNS})
                             for i, key in enumerate(["10.500", "40.250"])])
    features.to_csv(root / "dataset" / "features.csv", index=False)


def _tiny_package(root: Path) -> dict:
    return data_package.package(root, "tiny", "t", "d", data_package.dataset_tables(), {"bed": {"seed": 10007}},
                                {"bed": 10007}, [{"liggghts_version": "LIGGGHTS 3.8.0"}])


@pytest.mark.unit
def test_every_column_of_the_package_is_the_vocabularys_type_unit_and_meaning(tmp_path):
    _tiny_dataset(tmp_path)
    described = _tiny_package(tmp_path)
    fields = {f["name"]: f for resource in described["resources"] for f in resource["schema"]["fields"]}
    depth = fields[vocabulary.LABEL_COLUMN]
    assert (depth["type"], depth["unit"]) == ("number", "m") and "maximum penetration" in depth["description"]
    assert fields["included"]["type"] == "boolean" and fields["density_key"]["type"] == "string"
    for feature in vocabulary.FEATURES:
        assert fields[feature.column] == {"name": feature.column, "type": "number",
                                          "description": feature.meaning, "unit": feature.si_unit}
    assert described["version"] == described["provenance"]["workflow_version"] == VERSION
    assert described["provenance"]["engine_versions"] == ["LIGGGHTS 3.8.0"]
    assert described["licenses"][0]["name"] == "MIT"


@pytest.mark.unit
def test_a_table_whose_columns_differ_from_the_vocabulary_is_refused_by_name(tmp_path):
    _tiny_dataset(tmp_path)
    drops = pd.read_csv(tmp_path / "dataset" / "drops.csv").assign(my_column=1.0)
    drops.to_csv(tmp_path / "dataset" / "drops.csv", index=False)
    with pytest.raises(ValueError, match=r"drops\.csv: its columns are not the vocabulary's.*my_column"):
        _tiny_package(tmp_path)


@pytest.mark.integration
def test_frictionless_finds_a_changed_file_and_a_value_of_the_wrong_type(tmp_path):
    _tiny_dataset(tmp_path)
    data_package.write(tmp_path / "datapackage.json", _tiny_package(tmp_path))
    assert frictionless_validate(tmp_path / "datapackage.json").returncode == 0
    features = tmp_path / "dataset" / "features.csv"
    text = features.read_text()
    features.write_text(text.replace("0.05,", "0.06,", 1))         # same size, other bytes
    result = frictionless_validate(tmp_path / "datapackage.json")
    assert result.returncode != 0 and "hash-count" in result.stdout
    features.write_text(text)
    drops = tmp_path / "dataset" / "drops.csv"
    drops.write_text(drops.read_text().replace(",True", ",yes", 1))
    data_package.write(tmp_path / "datapackage.json", _tiny_package(tmp_path))   # hashes right, value wrong
    result = frictionless_validate(tmp_path / "datapackage.json")
    assert result.returncode != 0 and "type-error" in result.stdout


def _shipped_packages() -> list[Path]:
    studies = sorted(p for p in (RESULTS / "studies").iterdir() if (p / "dataset" / "drops.csv").is_file())
    packages = [RESULTS / data_package.PACKAGE_FILE, *(study / data_package.PACKAGE_FILE for study in studies)]
    assert len(packages) > 1 and all(p.is_file() for p in packages), "a shipped dataset has no data package"
    return packages


@pytest.mark.integration
def test_frictionless_validate_passes_on_every_shipped_data_package():
    for package in _shipped_packages():
        result = frictionless_validate(package)
        assert result.returncode == 0, f"{package}:\n{result.stdout[-2000:]}"


@pytest.mark.integration
def test_the_shipped_campaign_package_describes_every_drop_with_todays_vocabulary():
    shipped = json.loads((RESULTS / data_package.PACKAGE_FILE).read_text())
    drops = vocabulary.read_drops(RESULTS / "dataset" / "drops.csv")
    expected = data_package.dataset_tables() + [data_package.trajectory_table(k) for k in drops["density_key"]]
    assert [r["path"] for r in shipped["resources"]] == [t.path for t in expected]
    for resource, table in zip(shipped["resources"], expected):
        assert resource["schema"]["fields"] == [data_package.field(c) for c in table.columns], resource["name"]
    assert shipped["version"] == VERSION
    assert shipped["provenance"]["bed_seeds"] == {"bed": yaml.safe_load((REPO / "config.yaml").read_text())["bed"]["seed"]}


# -------------------------------------------------------------------------------- the archive


@pytest.mark.integration
def test_make_dist_gives_the_same_bytes_twice_and_after_a_touch_and_checks_its_sums(tmp_path):
    tool = REPO / "workflow" / "tools" / "dist.py"
    outs = [tmp_path / "first.tar.gz", tmp_path / "second.tar.gz"]
    subprocess.run([sys.executable, str(tool), "--out", str(outs[0])], cwd=REPO, check=True, capture_output=True)
    os.utime(REPO / "CHANGELOG.md")           # a newer file time changes nothing in the archive
    made = subprocess.run([sys.executable, str(tool), "--out", str(outs[1])], cwd=REPO, check=True,
                          capture_output=True, text=True)
    digests = [hashlib.sha256(out.read_bytes()).hexdigest() for out in outs]
    assert digests[0] == digests[1] and digests[0] in made.stdout
    with tarfile.open(outs[0]) as tar:
        names = tar.getnames()
        root = distribution.ARCHIVE_NAME
        for name in ("README.md", "LICENSE", "CITATION.cff", "CHANGELOG.md", "SHA256SUMS", "config.yaml",
                     "results/datapackage.json", "results/dataset/drops.csv", "results/report/report.pdf",
                     "results/bed/integrity.json"):
            assert f"{root}/{name}" in names, name
        tar.extractall(tmp_path / "x", filter="data")
    unpacked = tmp_path / "x" / root
    assert subprocess.run(["sha256sum", "--quiet", "-c", "SHA256SUMS"], cwd=unpacked).returncode == 0
    assert frictionless_validate(unpacked / "results" / "datapackage.json").returncode == 0
    assert f"release {VERSION}" in (unpacked / "README.md").read_text()


@pytest.mark.unit
def test_an_archive_is_refused_when_a_file_differs_from_its_data_package(tmp_path):
    results = tmp_path / "results"
    _tiny_dataset(results)
    data_package.write(results / "datapackage.json", _tiny_package(results))
    (results / "dataset" / "drops.csv").write_text("changed\n")
    with pytest.raises(distribution.DistributionError, match=r"drops\.csv: differs from its data package"):
        distribution.members(REPO, results)
