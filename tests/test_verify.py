"""make verify's comparison: every rerun output against the shipped drop's integrity record,
the stop record field by field without the wall time."""
import json
import subprocess
import sys
from pathlib import Path

from penetration.operations import verify
from penetration.runtime import MalformedFileError, RECORD_NAME, write_record
import pytest

pytestmark = pytest.mark.unit


def _drop(folder, trajectory="step time\n0 0.0\n", wall=90.0, blocks=5, **extra):
    folder.mkdir(parents=True)
    for name in verify.COMPARED_FILES:
        (folder / name).write_text(trajectory if name == "trajectory.txt" else f"{name}\n")
    (folder / "stop.json").write_text(json.dumps({"blocks_run": blocks, "wall_time_s": wall, **extra}))
    write_record(folder, [*verify.COMPARED_FILES, "stop.json"], {}, "test")
    return folder


def test_identical_drops_differ_only_in_wall_time(tmp_path):
    rows = verify.compare_drop(_drop(tmp_path / "a"), _drop(tmp_path / "b", wall=120.5))
    assert [r["file"] for r in rows] == [*verify.COMPARED_FILES, "stop.json"]
    assert all(r["identical"] for r in rows)


def test_the_cpu_time_is_measured_not_simulated(tmp_path):
    rows = verify.compare_drop(_drop(tmp_path / "a", cpu_time_s=80.0), _drop(tmp_path / "b", cpu_time_s=95.5))
    assert all(r["identical"] for r in rows)


def test_one_changed_byte_or_stop_field_is_a_difference(tmp_path):
    shipped = _drop(tmp_path / "a")
    rows = verify.compare_drop(shipped, _drop(tmp_path / "b", trajectory="step time\n0 0.1\n", blocks=6))
    verdict = {r["file"]: r["identical"] for r in rows}
    assert verdict["trajectory.txt"] is False and verdict["stop.json"] is False
    assert verdict["blocks.txt"] is True
    assert rows[-1]["differing_fields"] == ["blocks_run"]
    assert any("DIFFERENT" in line for line in verify.format_rows("10.000", rows))


def test_pick_is_seeded_and_bounded():
    keys = [f"{k:.3f}" for k in range(10, 30)]
    assert verify.pick(keys, 3, seed=4) == verify.pick(list(reversed(keys)), 3, seed=4)
    assert len(set(verify.pick(keys, 3, seed=4))) == 3
    assert verify.pick(keys, 50, seed=1) == sorted(keys)


def test_a_field_added_to_the_stop_record_since_is_reported_not_failed(tmp_path):
    rows = verify.compare_drop(_drop(tmp_path / "a"), _drop(tmp_path / "b", timestep_s=1e-6))
    assert all(r["identical"] for r in rows)
    assert rows[-1]["new_fields"] == ["timestep_s"]
    assert "not in the shipped record: timestep_s" in verify.format_rows("10.000", rows)[-1]


def test_the_rerun_is_compared_with_the_record_not_with_a_shipped_file_changed_since(tmp_path):
    shipped, rerun = _drop(tmp_path / "a"), _drop(tmp_path / "b")
    (shipped / "blocks.txt").write_text("blocks.TXT\n")  # same size, other bytes
    with pytest.raises(MalformedFileError, match=r"shipped drop changed since it was recorded: .*blocks.txt: sha256"):
        verify.compare_drop(shipped, rerun)
    (shipped / RECORD_NAME).unlink()
    with pytest.raises(MalformedFileError, match="no integrity record to verify against"):
        verify.shipped_record(shipped)


def test_the_tool_reads_an_overlay_as_snakemake_does(tmp_path):
    # `make verify CONFIG=config/independent_beds.yaml` passes an overlay: merged onto config.yaml
    # it names a results folder, here one without drops, so nothing is rerun.
    overlay = tmp_path / "overlay.yaml"
    overlay.write_text(f"results_dir: {tmp_path / 'results'}\n")
    tool = Path(__file__).resolve().parents[1] / "workflow" / "tools" / "verify.py"
    result = subprocess.run([sys.executable, str(tool), "--configfile", str(overlay), "--drops", "1"],
                            capture_output=True, text=True, cwd=tmp_path)
    assert result.returncode == 2 and result.stderr.strip() == \
        f"no recorded drops of the campaign under {tmp_path / 'results'}: nothing to verify", result.stderr
    overlay.write_text("drop: {max_blocks: 0}\n")
    result = subprocess.run([sys.executable, str(tool), "--configfile", str(overlay)], capture_output=True, text=True)
    assert result.returncode == 2 and result.stderr.startswith("verify: invalid configuration"), result.stderr
    assert "config key 'drop.max_blocks'" in result.stderr and "Traceback" not in result.stderr, result.stderr
