"""Scale-out, end to end: the reduced bed through a real Slurm with the shipped profile, and
drops on 2 MPI ranks, each compared with the local serial run of conftest.reduced_run.

The Slurm tests start a single-node cluster on this machine (tests/slurm_cluster.py: munge,
MariaDB, slurmdbd, slurmctld, slurmd, all under a temporary folder) and tear it down after
the module. They skip only when the Slurm binaries are missing; `make setup` installs them.
"""
import gzip
import json
import re
import shutil
import subprocess
import sys
import tempfile
from datetime import datetime
from pathlib import Path

import pandas as pd
import pytest
import yaml

import slurm_cluster
from penetration.simulation import liggghts
from penetration.analysis import trajectory
from penetration.config import load_config

REPO = Path(__file__).resolve().parents[1]
REDUCED = REPO / "config" / "reduced.yaml"
RAW_OUTPUTS = ("trajectory.txt", "blocks.txt", "snapshot_050ms.csv", "snapshot_final.csv")

pytestmark = [pytest.mark.e2e, pytest.mark.integration]


def snakemake(workdir, *args, env=None, configfiles=(REDUCED,), timeout=1800):
    command = [sys.executable, "-m", "snakemake", *args, "--snakefile", str(REPO / "Snakefile"),
               "--directory", str(workdir), "--configfile", *map(str, configfiles)]
    result = subprocess.run(command, capture_output=True, text=True, env=env, timeout=timeout)
    output = result.stdout + result.stderr
    if result.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{output[-6000:]}")
    return output


def campaign_keys(out: Path) -> list[str]:
    return list(pd.read_csv(out / "campaign" / "densities.csv", dtype={"density_key": str}).density_key)


# --- Slurm ------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def cluster():
    missing = slurm_cluster.missing_binaries()
    if missing:
        pytest.skip(f"Slurm binaries not installed ({', '.join(missing)}); `make setup` installs "
                    "slurmctld, slurmd, slurm-client, slurmdbd, munge and mariadb-server")
    # Short path under /tmp: the munge and MariaDB sockets must fit in 107 bytes.
    root = Path(tempfile.mkdtemp(prefix="slurm-", dir="/tmp"))
    try:
        with slurm_cluster.LocalSlurm(root / "cluster") as local:
            yield local
    finally:
        shutil.rmtree(root, ignore_errors=True)


def site_profile(cluster, folder: Path) -> Path:
    """The shipped profile, pointed at this cluster the way a user points it at theirs: the two
    site settings. Status polling is made quick, as a two-minute test needs (the plugin's
    defaults wait 40 s before the first check)."""
    profile = yaml.safe_load((REPO / "profiles" / "slurm" / "config.yaml").read_text())
    site = profile["default-resources"]
    assert set(site) == {"slurm_partition", "slurm_account"}
    site.update(slurm_partition=slurm_cluster.PARTITION, slurm_account=slurm_cluster.ACCOUNT)
    profile.update({"slurm-init-seconds-before-status-checks": 1, "seconds-between-status-checks": 2,
                    "latency-wait": 5, "jobs": 2})
    folder.mkdir()
    (folder / "config.yaml").write_text(yaml.safe_dump(profile))
    return folder


def sacct_jobs(cluster, since: str) -> pd.DataFrame:
    fields = ["JobIDRaw", "JobName", "State", "Comment", "Account", "Partition", "NodeList", "AllocCPUS"]
    text = cluster.run("sacct", "-X", "--parsable2", "--noheader", "--starttime", since,
                       f"--format={','.join(f'{f}%300' for f in fields)}").stdout
    rows = [line.split("|") for line in text.splitlines() if line.strip()]
    return pd.DataFrame(rows, columns=fields)


@pytest.fixture(scope="module")
def slurm_run(cluster, tmp_path_factory):
    """settle, 8 drops, their trajectories and the dataset of the reduced bed, all as Slurm jobs."""
    workdir = tmp_path_factory.mktemp("slurm")
    profile = site_profile(cluster, workdir / "profile")
    since = datetime.now().strftime("%Y-%m-%dT%H:%M:%S")
    out = workdir / load_config(REDUCED)["results_dir"]
    output = snakemake(workdir, f"{out.relative_to(workdir)}/dataset/drops.csv", "--profile", str(profile),
                       env=cluster.env)
    run_id = re.search(r"SLURM run ID: (\S+)", output).group(1)
    return out, sacct_jobs(cluster, since), run_id


@pytest.mark.slurm
def test_sacct_shows_the_settle_and_every_drop_as_completed_slurm_jobs(slurm_run):
    out, jobs, run_id = slurm_run
    mine = jobs[jobs.JobName == run_id]
    assert len(mine) == len(jobs), jobs  # nothing else ran on this cluster
    drops = mine[mine.Comment.str.startswith("rule_drop_")]
    keys = sorted(drops.Comment.str.extract(r"^rule_drop_wildcards_([\d.]+)$")[0])
    assert set(drops.AllocCPUS) == {"1"}  # serial drops: one CPU each
    assert keys == sorted(campaign_keys(out))
    assert (mine.Comment == "rule_settle_bed_wildcards_bed").sum() == 1  # the shared bed's {bed_dir}
    assert set(mine.Comment.str.extract(r"^rule_([a-z_]+?)(?:_wildcards_.*)?$")[0]) == {
        "sample_densities", "settle_bed", "drop", "parse_trajectory", "build_dataset"}
    assert set(mine.State) == {"COMPLETED"}, mine
    # The profile's site settings reached sbatch, and the jobs ran on the cluster's node.
    assert set(mine.Account) == {slurm_cluster.ACCOUNT}
    assert set(mine.Partition) == {slurm_cluster.PARTITION}
    assert set(mine.NodeList) == {slurm_cluster.NODE}


@pytest.mark.slurm
def test_slurm_results_are_bit_identical_to_the_local_run(slurm_run, reduced_run):
    out, _, _ = slurm_run
    local_dir, config = reduced_run
    local = local_dir / config["results_dir"]
    assert (out / "bed" / "bed.restart").read_bytes() == (local / "bed" / "bed.restart").read_bytes()
    keys = campaign_keys(out)
    assert keys == campaign_keys(local)
    for key in keys:
        for name in RAW_OUTPUTS:
            assert (out / "drops" / f"rho_{key}" / name).read_bytes() == \
                (local / "drops" / f"rho_{key}" / name).read_bytes(), (key, name)
        # gzip headers carry a time stamp: compare the content.
        parsed = [gzip.decompress((d / "trajectories" / f"rho_{key}.csv.gz").read_bytes()) for d in (out, local)]
        assert parsed[0] == parsed[1], key
    assert (out / "dataset" / "features.csv").read_bytes() == (local / "dataset" / "features.csv").read_bytes()
    drops = [pd.read_csv(d / "dataset" / "drops.csv").drop(columns="wall_time_s") for d in (out, local)]
    pd.testing.assert_frame_equal(drops[0], drops[1])


@pytest.mark.slurm
def test_a_study_runs_its_new_drops_as_slurm_jobs_with_the_same_profile(cluster, slurm_run, tmp_path):
    """`--profile profiles/slurm --config study=<name>`: a study's drop in the store is one
    Slurm job, on the bed of the campaign run before it, and the study's dataset follows."""
    out, _, _ = slurm_run
    workdir = out.parents[len(Path(load_config(REDUCED)["results_dir"]).parts) - 1]  # slurm_run's
    gap = load_config(REDUCED)["drop"]["gap_m"]
    study = tmp_path / "slurm_toy.yaml"
    study.write_text(yaml.safe_dump({"description": "one higher drop", "factors": [
        {"key": "drop.gap_m", "label": "gap", "values": [gap + 0.004]},
        {"key": "density_kg_m3", "label": "rho", "values": [float(campaign_keys(out)[0])]}]}))
    since = datetime.now().strftime("%Y-%m-%dT%H:%M:%S")
    snakemake(workdir, f"{out.relative_to(workdir)}/studies/slurm_toy/dataset/drops.csv", "--profile",
              str(workdir / "profile"), "--config", f"study={study}", env=cluster.env)
    jobs = sacct_jobs(cluster, since)
    rules = jobs.Comment.str.extract(r"^rule_([a-z_]+?)(?:_wildcards_.*)?$")[0]
    assert sorted(rules) == ["parse_store_trajectory", "store_drop", "study_dataset"], jobs
    assert set(jobs.State) == {"COMPLETED"}, jobs
    drops = pd.read_csv(out / "studies" / "slurm_toy" / "dataset" / "drops.csv")
    assert len(drops) == 1 and drops["drop_folder"].iloc[0].startswith("store/drops/")
    assert (out / drops["drop_folder"].iloc[0] / "integrity.json").exists()


@pytest.mark.slurm
@pytest.mark.mpi
def test_a_drop_with_two_mpi_ranks_runs_as_one_slurm_job_of_two_tasks(cluster, slurm_run, tmp_path):
    """liggghts.mpi_ranks = 2: the settle and the drop are MPI jobs of 2 tasks, and mpirun
    finds its 2 slots in the allocation."""
    out, _, _ = slurm_run
    key = campaign_keys(out)[0]
    mpi = tmp_path / "mpi.yaml"
    mpi.write_text(yaml.safe_dump({"results_dir": "results/mpi", "liggghts": {"mpi_ranks": 2}}))
    profile = site_profile(cluster, tmp_path / "profile")
    since = datetime.now().strftime("%Y-%m-%dT%H:%M:%S")
    snakemake(tmp_path, f"results/mpi/drops/rho_{key}/stop.json", "--profile", str(profile),
              env=cluster.env, configfiles=(REDUCED, mpi))
    jobs = sacct_jobs(cluster, since)
    assert sorted(jobs.Comment) == [f"rule_drop_wildcards_{key}", "rule_settle_bed_wildcards_bed"], jobs
    # Two tasks of one CPU each (sacct reports no task count for the allocation itself).
    assert set(jobs.State) == {"COMPLETED"} and set(jobs.AllocCPUS) == {"2"}, jobs
    for log in (tmp_path / "results/mpi/logs/bed/settle.log", tmp_path / f"results/mpi/logs/drops/rho_{key}.log"):
        text = log.read_text()
        assert "2 by 1 by 1 MPI processor grid" in text and " on 2 procs " in text, log


# --- MPI without Slurm ------------------------------------------------------------------------


@pytest.mark.mpi
def test_a_drop_on_two_ranks_follows_the_serial_drop(reduced_run, tmp_path):
    """The same drop on 2 ranks (box split in x) through liggghts.drop: free fall bit-identical
    to the serial run, the rest equal to round-off growing through the contacts."""
    if shutil.which("mpirun") is None:
        pytest.fail("mpirun is not installed: run `make setup` (openmpi-bin)")
    workdir, config = reduced_run
    local = workdir / config["results_dir"]
    key = campaign_keys(local)[0]
    config = load_config(REDUCED, overrides={"liggghts": {"mpi_ranks": 2}})
    outputs = liggghts.drop_outputs(tmp_path)
    record = liggghts.drop(config, float(key), local / "bed" / "bed.restart", local / "bed" / "grains.csv",
                           json.loads((local / "bed" / "bed.json").read_text()), outputs, tmp_path / "drop.log")
    log = (tmp_path / "drop.log").read_text()
    assert "2 by 1 by 1 MPI processor grid" in log and " on 2 procs " in log
    serial_stop = json.loads((local / "drops" / f"rho_{key}" / "stop.json").read_text())
    assert record["intruder_mass_kg"] == serial_stop["intruder_mass_kg"]
    interval = config["simulation"]["output_interval_s"]
    parallel = trajectory.read_raw(tmp_path / "trajectory.txt", interval)
    serial = trajectory.read_raw(local / "drops" / f"rho_{key}" / "trajectory.txt", interval)
    depth = [t.y_m.iloc[0] - t.y_m.min() for t in (parallel, serial)]
    assert abs(depth[0] - depth[1]) < 2e-3, depth
    n = min(len(parallel), len(serial))  # the runs may stop after different blocks
    parallel, serial = parallel.iloc[:n], serial.iloc[:n]
    drops = pd.read_csv(local / "dataset" / "drops.csv", dtype={"density_key": str}).set_index("density_key")
    contact = drops.loc[key, "contact_time_geometric_s"]
    before = (serial.time_s < contact - 1e-3).to_numpy()
    assert before.sum() > 10
    pd.testing.assert_frame_equal(parallel[before], serial[before], check_exact=True)
    # After contact round-off grows through the chaotic bed (measured for this drop: 3 um at
    # 10 ms after contact, 46 um at 20 ms, 1 mm in the final depth, checked above), so the
    # contact is compared only loosely.
    early = ((serial.time_s >= contact) & (serial.time_s < contact + 0.02)).to_numpy()
    gap = (parallel.y_m - serial.y_m).abs()[early]
    assert gap.max() < 1e-4, gap.max()
