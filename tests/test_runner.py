"""The LIGGGHTS runner's own logic, without LIGGGHTS."""
import logging
import os
import shutil
import signal
import threading
import time
from pathlib import Path

from penetration.runtime import RECORD_NAME
from penetration.simulation import liggghts, records
import pytest

pytestmark = pytest.mark.unit


def test_decks_are_copied_into_the_run_folder_before_liggghts_starts(tmp_path):
    """An edit of decks/ during a campaign must not reach a drop that is already running."""
    variables = {"common_file": liggghts.DECKS_DIR / "common.in", "restart_file": tmp_path / "bed.restart",
                 "friction": 0.3}
    deck, rewritten = liggghts._snapshot_decks(liggghts.DECKS_DIR / "in.drop", variables, tmp_path)
    assert deck == tmp_path / "deck.in.drop"
    assert deck.read_bytes() == (liggghts.DECKS_DIR / "in.drop").read_bytes()
    assert rewritten["common_file"] == tmp_path / "deck.common.in"
    assert rewritten["common_file"].read_bytes() == (liggghts.DECKS_DIR / "common.in").read_bytes()
    assert rewritten["restart_file"] == tmp_path / "bed.restart"  # not a deck: left alone
    assert rewritten["friction"] == 0.3
    command = liggghts.deck_command("liggghts", deck, rewritten, tmp_path / "log")
    assert command[:5] == ["liggghts", "-in", str(deck), "-log", str(tmp_path / "log")]
    assert ["-var", "common_file", str(tmp_path / "deck.common.in")] == command[5:8]


def test_output_names_of_drop_and_settle_are_those_of_their_rules_and_records():
    rule_text = (Path(liggghts.__file__).parents[2] / "rules" / "simulate.smk").read_text()
    for name in [*liggghts.DROP_OUTPUT_NAMES.values(), RECORD_NAME]:
        assert f"rho_{{{{density_key}}}}/{name}\"" in rule_text, name
    for name in [*records.BED_FILES, RECORD_NAME]:
        assert f"{{{{bed_dir}}}}/{name}\"" in rule_text, name
    assert set(records.DROP_FILES) == set(liggghts.DROP_OUTPUT_NAMES.values())


@pytest.mark.parametrize("signal_number", [signal.SIGTERM, signal.SIGINT, signal.SIGHUP])
def test_every_interrupting_signal_becomes_one_interruption_naming_it(signal_number):
    with pytest.raises(liggghts.Interrupted, match=f"interrupted by {signal.Signals(signal_number).name}"):
        with liggghts._terminate_raises():
            os.kill(os.getpid(), signal_number)
            time.sleep(1)  # the handler raises before this ends
    assert signal.getsignal(signal_number) is not None  # the previous handler is back


def test_an_interrupted_run_logs_the_signal_and_where_it_was(tmp_path, caplog):
    deck = tmp_path / "in.sleep"
    deck.write_text("print DROP_BLOCK 1 of 60\nshell sleep 30\n")
    fake = tmp_path / "liggghts"
    # A stand-in that writes the deck's DROP_BLOCK line to its -log file, then sleeps.
    fake.write_text("#!/bin/sh\nwhile [ $# -gt 0 ]; do [ \"$1\" = -log ] && log=$2; shift; done\n"
                    "echo 'DROP_BLOCK 1 of 60 t 0.05' > \"$log\"; exec sleep 30\n")
    fake.chmod(0o755)
    timer = threading.Timer(2.5, os.kill, (os.getpid(), signal.SIGHUP))
    timer.start()
    with caplog.at_level(logging.INFO, logger="penetration"), pytest.raises(liggghts.Interrupted):
        liggghts.run_deck(str(fake), deck, {}, tmp_path / "drop.log", tmp_path)
    timer.cancel()
    assert "interrupted by SIGHUP after DROP_BLOCK 1 of 60 t 0.05 of deck.in.sleep" in caplog.text


def test_a_run_reports_the_cpu_time_of_the_binary_and_its_children(tmp_path):
    """The kernel's count at exit: a stand-in that spends ~0.4 s of CPU in a child, then sleeps."""
    deck = tmp_path / "in.burn"
    deck.write_text("")
    fake = tmp_path / "liggghts"
    fake.write_text("#!/bin/sh\n" + shutil.which("python3") + " -c 'import time\nt = time.process_time()\n"
                    "while time.process_time() - t < 0.4: pass'\nsleep 0.5\n")
    fake.chmod(0o755)
    result = liggghts.run_deck(str(fake), deck, {}, tmp_path / "run.log", tmp_path)
    assert 0.4 <= result.cpu_time_s < result.wall_time_s - 0.3  # the child's CPU counts, the sleep does not


def test_stale_run_folders_of_killed_runs_are_cleared_and_nothing_else(tmp_path):
    (tmp_path / ".drop-abc123").mkdir()
    (tmp_path / ".drop-abc123" / "trajectory.txt").write_text("partial")
    (tmp_path / "stop.json").write_text("{}")
    (tmp_path / ".settle-x").mkdir()
    cleared = liggghts.clear_stale_run_folders(tmp_path, ".drop-")
    assert cleared == [tmp_path / ".drop-abc123"]
    assert sorted(p.name for p in tmp_path.iterdir()) == [".settle-x", "stop.json"]


def test_a_job_starts_by_removing_the_record_it_will_replace_and_nothing_else(tmp_path):
    for name in (RECORD_NAME, RECORD_NAME + ".damaged", "stop.json", "trajectory.txt"):
        (tmp_path / name).write_text("{}")
    liggghts.clear_records(tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["stop.json", "trajectory.txt"]


def test_a_run_that_ends_early_on_a_full_disk_says_so(tmp_path, monkeypatch):
    usage = shutil.disk_usage(tmp_path)._replace(free=2 * 2**20)
    monkeypatch.setattr(liggghts.shutil, "disk_usage", lambda path: usage)
    with pytest.raises(liggghts.LiggghtsError, match=rf"without printing DROP_STOP; no space left on device: {tmp_path} \(2.0 MiB free\)"):
        liggghts._marker("", "DROP_STOP", tmp_path / "drop.log")


def test_a_run_whose_spheres_left_the_plane_is_refused_naming_it(tmp_path):
    # decks/common.in holds nothing at z = 0 but the symmetry of the forces: the runner checks.
    liggghts.check_in_plane(0.0, "drop rho = 27.5 kg/m^3", tmp_path / "log")
    with pytest.raises(liggghts.LiggghtsError, match=r"^drop rho = 27.5 kg/m\^3: the spheres' z spread over 1e-12 m"):
        liggghts.check_in_plane(1e-12, "drop rho = 27.5 kg/m^3", tmp_path / "log")
    assert "DROP_DONE z_extent ${z_extent}" in (liggghts.DECKS_DIR / "in.drop").read_text()
