"""Scale-out settings without running LIGGGHTS: the MPI keys, job resources, the Slurm profile."""
import copy
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from penetration.simulation import cluster
from penetration.simulation import liggghts
from penetration.config import ConfigError, load_config, validate

pytestmark = pytest.mark.integration

REPO = Path(__file__).resolve().parents[1]
with open(REPO / "config.yaml") as stream:
    DEFAULT = yaml.safe_load(stream)


def with_liggghts(**values):
    config = copy.deepcopy(DEFAULT)
    config["liggghts"] = config.get("liggghts", {}) | values
    return config


@pytest.mark.parametrize("values, key", [
    ({"mpi_ranks": 0}, "liggghts.mpi_ranks"),
    ({"mpi_ranks": -2}, "liggghts.mpi_ranks"),
    ({"mpi_ranks": 1.5}, "liggghts.mpi_ranks"),
    ({"mpi_ranks": "2"}, "liggghts.mpi_ranks"),
    ({"mpi_ranks": 2, "mpirun": "mpirun; rm -rf /"}, "liggghts.mpirun"),
    ({"mpi_rank": 2}, "liggghts"),  # misspelled
])
def test_bad_mpi_settings_are_refused_naming_the_key(values, key):
    with pytest.raises(ConfigError) as error:
        validate(with_liggghts(**values))
    assert f"'{key}'" in str(error.value)


def test_one_rank_written_out_is_the_same_config_as_none():
    """mpi_ranks: 1 must give the simulation rules the same params as no key (no rerun)."""
    plain = validate(copy.deepcopy(DEFAULT))
    explicit = validate(with_liggghts(mpi_ranks=1, mpirun="/opt/mpi/bin/mpirun"))
    assert explicit["liggghts"] == plain["liggghts"]
    assert not {"mpi_ranks", "mpirun"} & set(plain["liggghts"])
    assert validate(with_liggghts(mpi_ranks=4))["liggghts"]["mpi_ranks"] == 4


def test_one_rank_launches_the_plain_serial_command():
    assert liggghts.launch(validate(copy.deepcopy(DEFAULT))) == (["liggghts"], {})


def test_n_ranks_launch_mpirun_with_an_x_split_grid(tmp_path):
    fake = tmp_path / "mympirun"
    fake.write_text("#!/bin/sh\n")
    fake.chmod(0o755)
    config = validate(with_liggghts(mpi_ranks=3, mpirun=str(fake)))
    assert liggghts.launch(config) == ([str(fake), "-np", "3", "liggghts"], {"px": 3})


def test_a_missing_mpi_launcher_is_reported_with_its_key():
    config = validate(with_liggghts(mpi_ranks=2, mpirun="no-such-mpirun"))
    with pytest.raises(liggghts.LiggghtsError, match=r"'liggghts\.mpirun'.*no-such-mpirun"):
        liggghts.launch(config)


def test_liggghts_and_mpirun_get_no_slurm_variables(monkeypatch):
    monkeypatch.setenv("SLURM_STEP_ID", "0")
    monkeypatch.setenv("SLURM_JOB_ID", "42")
    monkeypatch.setenv("PMIX_RANK", "0")
    monkeypatch.setenv("HOME_MARKER", "kept")
    for mpi in (False, True):
        env = liggghts._child_environment(mpi=mpi)
        assert not any(name.startswith(("SLURM_", "PMIX_")) for name in env)
        assert env["HOME_MARKER"] == "kept"
    parallel = liggghts._child_environment(mpi=True)
    assert parallel["OMPI_MCA_hwloc_base_binding_policy"] == "none"
    assert parallel["OMPI_MCA_mpi_yield_when_idle"] == "1"
    if os.geteuid() == 0:
        assert parallel["OMPI_ALLOW_RUN_AS_ROOT"] == "1"
    monkeypatch.setenv("OMPI_MCA_hwloc_base_binding_policy", "core")
    assert liggghts._child_environment(mpi=True)["OMPI_MCA_hwloc_base_binding_policy"] == "core"


def test_mpirun_messages_are_reported_without_their_dash_frames():
    screen = "LIGGGHTS (Version ...)\n-----\nThere are not enough slots available\n  in the system\n-----\n\n"
    assert liggghts._last_message(screen) == "in the system"


def test_simulation_runtime_covers_the_safety_cap_and_grows_with_the_bed():
    default = load_config(REPO / "config.yaml")
    big = load_config(REPO / "config" / "big.yaml", overrides={"liggghts": {"mpi_ranks": 1}})
    drop = cluster.simulation_resources(default, "drop")
    # 60 blocks of 50 000 steps on 2701 atoms at the conservative rate, plus the overhead.
    cap_s = 60 * 50_000 * 2701 / cluster.ATOM_STEPS_PER_S
    assert drop["runtime"] >= cap_s / 60 + cluster.OVERHEAD_MIN
    assert drop["cpus_per_task"] == 1 and "mpi" not in drop and "tasks" not in drop
    big_drop = cluster.simulation_resources(big, "drop")
    assert big_drop["runtime"] > 8 * drop["runtime"]
    assert big_drop["mem_mb"] > drop["mem_mb"]
    settle = cluster.simulation_resources(default, "settle")
    assert settle["runtime"] >= 3.0 / 1e-6 * 2700 / cluster.ATOM_STEPS_PER_S / 60


def test_a_coarser_drop_time_step_asks_for_less_time():
    fine = cluster.simulation_resources(validate(copy.deepcopy(DEFAULT)), "drop")
    config = copy.deepcopy(DEFAULT)
    config["simulation"]["drop_timestep_s"] = 2 * config["simulation"]["timestep_s"]
    coarse = cluster.simulation_resources(validate(config), "drop")
    assert coarse["runtime"] - cluster.OVERHEAD_MIN == pytest.approx((fine["runtime"] - cluster.OVERHEAD_MIN) / 2, abs=1)


def test_mpi_jobs_ask_for_one_task_per_rank_and_less_time():
    serial = cluster.simulation_resources(validate(copy.deepcopy(DEFAULT)), "drop")
    four = cluster.simulation_resources(validate(with_liggghts(mpi_ranks=4)), "drop")
    assert four["tasks"] == 4 and four["nodes"] == 1 and four["mpi"] == "mpirun" and four["cpus_per_task"] == 1
    assert four["runtime"] < serial["runtime"]


def test_unknown_stage_is_refused():
    with pytest.raises(ValueError, match="stage"):
        cluster.simulation_resources(validate(copy.deepcopy(DEFAULT)), "parse")


def dry_run(*args):
    command = [sys.executable, "-m", "snakemake", "--snakefile", str(REPO / "Snakefile"), "-n", *args]
    return subprocess.run(command, capture_output=True, text=True, cwd=REPO)


def test_a_bad_mpi_rank_count_stops_snakemake_before_any_job(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("liggghts:\n  mpi_ranks: 0\n")
    result = dry_run("--directory", str(tmp_path / "work"), "--configfile", str(REPO / "config.yaml"), str(bad))
    assert result.returncode != 0
    output = result.stdout + result.stderr
    assert "mpi_ranks" in output and "minimum of 1" in output, output[-2000:]


def test_the_drop_rule_declares_mpi_tasks_for_mpi_ranks(tmp_path):
    two = tmp_path / "two.yaml"
    two.write_text("liggghts:\n  mpi_ranks: 2\n")
    # The target first: --configfile takes every path that follows it.
    result = dry_run("results/drops/rho_27.125/stop.json", "--directory", str(tmp_path / "work"),
                     "--configfile", str(REPO / "config.yaml"), str(two))
    assert result.returncode == 0, result.stderr[-2000:]
    drop_block = result.stdout.split("rule drop:")[1].split("\n\n")[0]
    for resource in ("tasks=2", "nodes=1", "mpi=mpirun", "cpus_per_task=1"):
        assert resource in drop_block, drop_block


def test_the_slurm_profile_leaves_only_site_settings_to_the_user():
    profile = yaml.safe_load((REPO / "profiles" / "slurm" / "config.yaml").read_text())
    assert profile["executor"] == "slurm"
    assert set(profile["default-resources"]) == {"slurm_partition", "slurm_account"}
    # The per-rule resources stay in the rules: a profile that set them would hide them.
    assert "set-resources" not in profile and "set-threads" not in profile


def test_every_cluster_job_declares_runtime_memory_and_cpus(tmp_path):
    """Each job of the full campaign carries its own runtime, mem_mb and cpus_per_task."""
    result = dry_run("--directory", str(tmp_path), "--configfile", str(REPO / "config.yaml"))
    assert result.returncode == 0, result.stderr[-2000:]
    jobs = re.findall(r"^(?:local)?rule (\w+):\n(.*?)^    resources: (.*?)$", result.stdout, re.M | re.S)
    assert len(jobs) > 200
    # sweep_windows is a localrule (it reads nine small files); all only collects the targets.
    on_submit_host = {"sweep_windows", "all"}
    for rule, _, resources in jobs:
        if rule in on_submit_host:
            continue
        for name in ("runtime=", "mem_mb=", "cpus_per_task="):
            assert name in resources, (rule, resources)
    assert {rule for rule, _, _ in jobs} > on_submit_host | {"settle_bed", "drop", "report"}
