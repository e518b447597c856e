"""The workflow as a user runs it: dry run of the full campaign, real reduced-bed run with LIGGGHTS.

The reduced-bed run is the end-to-end test: settle, 8 drops, dataset, models, figures, report,
in a temporary folder, with Debian's liggghts binary.
"""
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from penetration.runtime import RECORD_NAME
from penetration.simulation import liggghts
from penetration.analysis import trajectory
from penetration.config import load_config
from penetration.publish import figure_table
from penetration.release import VERSION

pytestmark = pytest.mark.integration

REPO = Path(__file__).resolve().parents[1]
REDUCED = REPO / "config" / "reduced.yaml"


def snakemake(workdir, *args, configfile=REDUCED, check=True):
    command = [sys.executable, "-m", "snakemake", "--snakefile", str(REPO / "Snakefile"),
               "--directory", str(workdir), "--configfile", str(configfile), *args]
    result = subprocess.run(command, capture_output=True, text=True)
    if check and result.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{result.stdout[-3000:]}\n{result.stderr[-5000:]}")
    return result


def planned_jobs(output: str) -> dict[str, int]:
    """Rule -> job count from the 'Job stats' table of a dry run."""
    counts = {}
    lines = output.splitlines()
    try:
        start = next(i for i, line in enumerate(lines) if line.startswith("Job stats"))
    except StopIteration:
        return counts
    for line in lines[start + 3:]:
        parts = line.split()
        if len(parts) != 2 or not parts[1].isdigit():
            break
        if parts[0] != "total":
            counts[parts[0]] = int(parts[1])
    return counts


def test_dry_run_of_the_full_campaign_plans_one_settle_and_100_drops(tmp_path):
    result = snakemake(tmp_path, "-n", configfile=REPO / "config.yaml")
    jobs = planned_jobs(result.stdout + result.stderr)
    # The campaign's 100 drops plus the extrapolation drops of "Beyond the paper".
    extra = len(load_config(REPO / "config.yaml")["beyond"]["extrapolation"]["densities_kg_m3"])
    assert jobs["settle_bed"] == 1
    assert jobs["drop"] == 100 + extra
    assert jobs["parse_trajectory"] == 100 + extra
    assert jobs["kd_profiles"] == 1 and jobs["tex_assessment"] == 1
    assert jobs["build_dataset"] == 1
    windows = len(set(load_config(REPO / "config.yaml")["features"]["windows_s"]))
    assert jobs["fit_models"] == windows
    assert jobs["report"] == 1


@pytest.mark.parametrize("section, key, value, says", [
    ("campaign", "density_min_kg_m3", 60.0, "config keys 'campaign.density_min_kg_m3'"),
    # a schema bound: one line naming the key, not Snakemake's dump of the schema
    ("drop", "gap_m", -0.01, "config key 'drop.gap_m': -0.01 is less than the minimum of 0 (placement gap"),
])
def test_a_bad_config_fails_before_any_job_naming_the_key(tmp_path, section, key, value, says):
    config = yaml.safe_load(REDUCED.read_text())
    config[section][key] = value
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(config))
    result = snakemake(tmp_path / "work", "-n", configfile=bad, check=False)
    assert result.returncode != 0
    said = result.stdout + result.stderr
    assert says in said and "Failed validating" not in said, said
    assert not (tmp_path / "work" / "results").exists()


# reduced_run (the real reduced-bed run every e2e test reads) is in conftest.py: the Slurm and
# MPI tests in test_scale_out.py compare against the same run.


def results(workdir, config):
    return workdir / config["results_dir"]


@pytest.mark.e2e
def test_reduced_run_produces_every_artifact(reduced_run):
    workdir, config = reduced_run
    out = results(workdir, config)
    drops = pd.read_csv(out / "dataset" / "drops.csv", dtype={"density_key": str})
    assert len(drops) == config["campaign"]["size"]
    assert drops["penetration_depth_m"].notna().all()
    metrics = json.loads((out / "models" / "window_050ms" / "metrics.json").read_text())
    assert set(metrics["models"]) == {"ridge", "random_forest"}
    assert (out / "report" / "report.pdf").stat().st_size > 10_000
    # The numbers in the PDF are those of the metrics artifact.
    text = subprocess.run(["pdftotext", str(out / "report" / "report.pdf"), "-"], capture_output=True,
                          text=True, check=True).stdout
    for scores in metrics["models"].values():
        assert f"{abs(scores['test_r2']):.3f}" in text
        assert f"{scores['test_mae_m'] * 1000:.2f}" in text
    for png in (out / "figures").glob("*.png"):
        assert png.stat().st_size > 5_000, png
    # The cost appendix: one row per drop, job times from the benchmark files.
    costs = pd.read_csv(out / "benchmarks" / "drop_costs.csv", dtype={"density_key": str})
    assert sorted(costs["density_key"]) == sorted(drops["density_key"])
    assert (costs["job_wall_time_s"] >= costs["liggghts_wall_time_s"]).all()
    assert "What the campaign cost" in text


@pytest.mark.e2e
def test_the_reduced_run_publishes_a_valid_data_package_and_names_its_version(reduced_run):
    workdir, config = reduced_run
    out = results(workdir, config)
    package = json.loads((out / "datapackage.json").read_text())
    drops = pd.read_csv(out / "dataset" / "drops.csv", dtype={"density_key": str})
    trajectories = [r["path"] for r in package["resources"] if r["name"].startswith("trajectory-")]
    assert trajectories == [f"trajectories/rho_{key}.csv.gz" for key in drops["density_key"]]
    assert package["provenance"]["workflow_version"] == VERSION
    assert package["provenance"]["bed_seeds"] == {"bed": config["bed"]["seed"]}
    frictionless = Path(sys.executable).parent / "frictionless"
    validated = subprocess.run([str(frictionless), "validate", str(out / "datapackage.json")],
                               capture_output=True, text=True)
    assert validated.returncode == 0, validated.stdout[-2000:]
    # Beds and drops made from this release on name it in their integrity records.
    for folder in [out / "bed", *(out / "drops" / f"rho_{key}" for key in drops["density_key"])]:
        assert json.loads((folder / "integrity.json").read_text())["workflow_version"] == VERSION, folder
    text = subprocess.run(["pdftotext", "-l", "1", str(out / "report" / "report.pdf"), "-"], capture_output=True,
                          text=True, check=True).stdout
    assert f"Version {VERSION} of the workflow" in text


@pytest.mark.e2e
def test_trajectories_are_complete_and_free_fall_is_exact_before_contact(reduced_run):
    workdir, config = reduced_run
    out = results(workdir, config)
    g = config["simulation"]["gravity_m_s2"]
    drops = pd.read_csv(out / "dataset" / "drops.csv", dtype={"density_key": str})
    for row in drops.itertuples():
        traj = trajectory.read(out / "trajectories" / f"rho_{row.density_key}.csv.gz")
        stop = json.loads((out / "drops" / f"rho_{row.density_key}" / "stop.json").read_text())
        np.testing.assert_allclose(np.diff(traj.time_s), config["simulation"]["output_interval_s"], rtol=1e-9)
        assert traj.time_s.iloc[-1] == pytest.approx(stop["physical_time_s"], rel=1e-9)
        before = traj.time_s < row.contact_time_geometric_s - 1e-3
        free_fall = stop["intruder_y0_m"] - 0.5 * g * traj.time_s[before] ** 2
        np.testing.assert_allclose(traj.y_m[before], free_fall, atol=1e-6, rtol=0)
        radius = config["drop"]["intruder_radius_m"]
        assert stop["intruder_mass_kg"] == pytest.approx(row.density_kg_m3 * 4 / 3 * math.pi * radius**3, rel=1e-12)
        mass_line = re.search(r"^DROP_INTRUDER count 1 mass (\S+)$",
                              (out / "logs" / "drops" / f"rho_{row.density_key}.log").read_text(), re.M)
        assert float(mass_line.group(1)) == pytest.approx(stop["intruder_mass_kg"], rel=1e-12)
        # One progress line per block in the runner log, with the wall time.
        progress = (out / "logs" / "drops" / f"rho_{row.density_key}.runner.log").read_text()
        blocks = re.findall(r"DROP_BLOCK (\d+) of (\d+) t \S+ depth \S+ mean_speed \S+ wall \d+ s", progress)
        assert [int(k) for k, _ in blocks] == list(range(1, stop["blocks_run"] + 1))
        assert {int(cap) for _, cap in blocks} == {config["drop"]["max_blocks"]}
    # The geometric contact time and the first departure from free fall agree to a few rows.
    lag = drops["contact_time_kinematic_s"] - drops["contact_time_geometric_s"]
    assert lag.between(0, 2e-3).all(), lag


@pytest.mark.e2e
def test_second_invocation_has_nothing_to_do(reduced_run):
    workdir, _ = reduced_run
    result = snakemake(workdir, "-n")
    assert planned_jobs(result.stdout + result.stderr) == {}, result.stdout[-2000:]


@pytest.mark.e2e
def test_the_snakemake_report_zip_holds_every_figure_of_the_table(reduced_run, tmp_path):
    workdir, _ = reduced_run
    archive = tmp_path / "report.zip"
    snakemake(workdir, "--report", str(archive))
    with zipfile.ZipFile(archive) as handle:
        names = handle.namelist()
        html = handle.read(next(n for n in names if n.endswith("/report.html"))).decode()
    for spec in figure_table.FIGURES:
        assert any(n.endswith(f"/{spec.name}.png") for n in names), f"{spec.name}.png not in the report"
    assert "Beyond the paper" in html and "Figures" in html  # the table's sections as categories


@pytest.mark.e2e
def test_a_figure_parameter_reruns_only_figures_and_report(reduced_run, tmp_path):
    workdir, _ = reduced_run
    config = yaml.safe_load(REDUCED.read_text())
    config["figures"]["dpi"] = config["figures"].get("dpi", 150) + 1
    changed = tmp_path / "changed.yaml"
    # safe_dump sorts the keys: a config in another key order must not look changed.
    changed.write_text(yaml.safe_dump(config))
    jobs = planned_jobs(snakemake(workdir, "-n", configfile=changed).stdout)
    assert jobs, "a changed figure parameter must rerun the figures"
    assert all(rule.startswith("fig") or rule in {"report", "tex_inputs", "all"} for rule in jobs), jobs


@pytest.mark.e2e
def test_a_serial_rerun_of_a_drop_is_bit_identical(reduced_run, tmp_path):
    workdir, config = reduced_run
    out = results(workdir, config)
    key = pd.read_csv(out / "campaign" / "densities.csv", dtype={"density_key": str}).density_key.iloc[0]
    outputs = liggghts.drop_outputs(tmp_path)
    liggghts.drop(config, float(key), out / "bed" / "bed.restart", out / "bed" / "grains.csv",
                  json.loads((out / "bed" / "bed.json").read_text()), outputs, tmp_path / "drop.log")
    for name in ("trajectory.txt", "blocks.txt", "snapshot_final.csv"):
        assert (tmp_path / name).read_bytes() == (out / "drops" / f"rho_{key}" / name).read_bytes(), name


@pytest.mark.e2e
def test_a_model_grid_change_reruns_models_not_drops(reduced_run, tmp_path):
    workdir, _ = reduced_run
    config = yaml.safe_load(REDUCED.read_text())
    config["models"]["ridge_alpha"] = config["models"]["ridge_alpha"] + [1000.0]
    changed = tmp_path / "changed.yaml"
    changed.write_text(yaml.safe_dump(config))
    jobs = planned_jobs(snakemake(workdir, "-n", configfile=changed).stdout)
    assert jobs.get("fit_models", 0) >= 1
    assert not {"settle_bed", "drop", "parse_trajectory", "build_dataset"} & set(jobs), jobs


@pytest.mark.e2e
def test_a_further_model_grid_change_reruns_the_intervals_not_the_paper_models(reduced_run, tmp_path):
    workdir, _ = reduced_run
    config = yaml.safe_load(REDUCED.read_text())
    config["models"]["k_nearest_neighbours"]["n_neighbors"] = [1]
    changed = tmp_path / "changed.yaml"
    changed.write_text(yaml.safe_dump(config))
    jobs = planned_jobs(snakemake(workdir, "-n", configfile=changed).stdout)
    assert jobs.get("prediction_intervals") == 1, jobs
    assert not {"fit_models", "repeated_kfold", "tex_inputs", "drop", "parse_trajectory"} & set(jobs), jobs


@pytest.mark.e2e
def test_every_prediction_has_an_interval_and_the_report_quotes_its_coverage(reduced_run):
    workdir, config = reduced_run
    out = results(workdir, config)
    folder = out / "prediction_intervals"
    intervals = pd.read_csv(folder / "intervals.csv.gz")
    coverage = pd.read_csv(folder / "coverage.csv")
    summary = json.loads((folder / "summary.json").read_text())
    levels = config["prediction_intervals"]["confidence_levels"]
    assert summary["paper_predictions_reproduced"] and summary["skipped_sets"] == {}
    # The reduced campaign has no independent beds; every other set has its drops.
    assert set(intervals["set"]) == {"test", "kfold", "extrapolation_within", "extrapolation_beyond"}
    assert intervals["covered"].tolist() == ((intervals["lower_m"] <= intervals["real_m"])
                                             & (intervals["real_m"] <= intervals["upper_m"])).tolist()
    assert (intervals["lower_m"] <= intervals["upper_m"]).all()
    # Every model, each of its methods, both levels, for each test drop; the paper's two point
    # predictions (CV+: the model on all training drops) are those of predictions.csv.
    shipped = pd.read_csv(out / "models" / "window_050ms" / "predictions.csv")
    shipped_test = shipped[shipped["split"] == "test"]
    test = intervals[intervals["set"] == "test"]
    assert sorted(test["drop_id"].unique()) == sorted(shipped_test["drop_id"].unique())
    assert len(test) == len(shipped_test["drop_id"].unique()) * len(levels) * (5 * 2 + 2)
    for name in ("ridge", "random_forest"):
        mine = test[(test["model"] == name) & (test["method"] == "cv_plus")].drop_duplicates("drop_id")
        theirs = shipped_test[shipped_test["model"] == name].set_index("drop_id").loc[mine["drop_id"]]
        assert mine["predicted_m"].tolist() == theirs["predicted_m"].tolist()
    # The coverage table is the intervals' own count.
    for row in coverage.itertuples():
        group = intervals[(intervals["set"] == row.set) & (intervals["model"] == row.model)
                          & (intervals["method"] == row.method) & np.isclose(intervals["confidence"], row.confidence)]
        assert row.coverage == pytest.approx(group["covered"].mean())
    table = pd.read_csv(folder / "models.csv")
    assert table["model"].tolist() == ["ridge", "random_forest", "hist_gradient_boosting", "gaussian_process",
                                       "k_nearest_neighbours"]
    text = " ".join(subprocess.run(["pdftotext", str(out / "report" / "report.pdf"), "-"], capture_output=True,
                                   text=True, check=True).stdout.split())
    assert "How sure is one prediction?" in text
    headline = coverage[(coverage["set"] == "test") & (coverage["model"] == "random_forest")
                        & (coverage["method"] == "cv_plus") & np.isclose(coverage["confidence"], max(levels))]
    quoted = re.search(r"CV\+ interval covers (\d+)\s?% of the test drops", text)
    assert quoted and int(quoted.group(1)) == round(headline["coverage"].iloc[0] * 100), text[:3000]


@pytest.mark.e2e
def test_a_material_change_reruns_the_settle_and_every_drop(reduced_run, tmp_path):
    workdir, config = reduced_run
    changed_config = yaml.safe_load(REDUCED.read_text())
    changed_config["material"]["friction"] = 0.31
    changed = tmp_path / "changed.yaml"
    changed.write_text(yaml.safe_dump(changed_config))
    jobs = planned_jobs(snakemake(workdir, "-n", configfile=changed).stdout)
    extra = len(config["beyond"]["extrapolation"]["densities_kg_m3"])
    assert jobs["settle_bed"] == 1 and jobs["drop"] == config["campaign"]["size"] + extra


@pytest.mark.e2e
@pytest.mark.parametrize("target", ["rho_27.1", "rho_27.125;touch_pwned", "rho_1e2.000", "rho_-3.000"])
def test_a_density_target_that_is_not_a_plain_number_is_refused(reduced_run, target):
    workdir, config = reduced_run
    result = snakemake(workdir, "-n", f"{config['results_dir']}/drops/{target}/stop.json", check=False)
    assert result.returncode != 0
    assert "MissingRuleException" in result.stdout + result.stderr or "No rule to produce" in result.stdout + result.stderr


@pytest.mark.e2e
def test_a_failing_liggghts_run_reports_its_error_and_leaves_nothing(reduced_run, tmp_path):
    workdir, config = reduced_run
    out = results(workdir, config)
    outputs = liggghts.drop_outputs(tmp_path / "drop")
    meta = json.loads((out / "bed" / "bed.json").read_text())
    with pytest.raises(liggghts.LiggghtsError, match=r"ERROR.*(restart|open)"):
        liggghts.drop(config, 20.0, tmp_path / "missing.restart", out / "bed" / "grains.csv", meta, outputs,
                      tmp_path / "drop.log")
    assert not any((tmp_path / "drop").iterdir())


@pytest.mark.e2e
def test_a_damaged_bed_is_refused_before_any_job_and_no_drop_is_lost(reduced_run):
    workdir, config = reduced_run
    out = results(workdir, config)
    keys = list(pd.read_csv(out / "campaign" / "densities.csv", dtype={"density_key": str}).density_key)
    meta = out / "bed" / "bed.json"
    text, stamp = meta.read_text(), meta.stat()
    before = {k: (out / "drops" / f"rho_{k}" / "stop.json").stat().st_mtime_ns for k in keys}
    try:
        meta.write_text(text[:120])  # truncated
        result = snakemake(workdir, "-j1", "--forcerun", "drop", f"{config['results_dir']}/drops/rho_{keys[0]}/stop.json",
                           check=False)
    finally:
        meta.write_text(text)
        os.utime(meta, ns=(stamp.st_atime_ns, stamp.st_mtime_ns))
    assert result.returncode != 0
    assert f"damaged bed: {config['results_dir']}/bed/bed.json: 120 bytes, the record says" in result.stdout + result.stderr
    after = {k: (out / "drops" / f"rho_{k}" / "stop.json").stat().st_mtime_ns for k in keys}
    assert after == before, "a finished drop was touched"


def _change_one_digit(path: Path) -> None:
    """The last digit of the file one higher (9 excepted): same size, so only the digest tells."""
    data = bytearray(path.read_bytes())
    i = max(i for i, b in enumerate(data) if chr(b) in "012345678")
    data[i] += 1
    path.write_bytes(bytes(data))


@pytest.mark.e2e
def test_a_drop_that_differs_from_its_record_is_rerun_alone_and_comes_back_identical(reduced_run):
    workdir, config = reduced_run
    out = results(workdir, config)
    keys = list(pd.read_csv(out / "campaign" / "densities.csv", dtype={"density_key": str}).density_key)
    victim = out / "drops" / f"rho_{keys[2]}"
    shipped = {name: (victim / name).read_bytes() for name in (*liggghts.DROP_OUTPUT_NAMES.values(), RECORD_NAME)}
    before = {k: (out / "drops" / f"rho_{k}" / "stop.json").stat().st_mtime_ns for k in keys if k != keys[2]}

    stop, stop_stamp = victim / "stop.json", (victim / "stop.json").stat()
    stop.write_text(shipped["stop.json"].decode()[:40])  # truncated: planned for a rerun, not refused
    result = snakemake(workdir, "-n")
    stop.write_bytes(shipped["stop.json"])
    os.utime(stop, ns=(stop_stamp.st_atime_ns, stop_stamp.st_mtime_ns))
    assert planned_jobs(result.stdout).get("drop") == 1, result.stdout
    assert f"damaged drop rho_{keys[2]}: {config['results_dir']}/drops/rho_{keys[2]}/stop.json: 40 bytes" in result.stderr

    _change_one_digit(victim / "trajectory.txt")  # the silent case: still parses, still plausible
    result = snakemake(workdir, "-n")
    jobs = planned_jobs(result.stdout)
    assert jobs.get("drop") == 1 and "settle_bed" not in jobs, jobs
    assert f"trajectory.txt: sha256 " in result.stderr and "(same size); it is run again" in result.stderr
    snakemake(workdir, "-j2")
    simulated = [name for name in shipped if name not in ("stop.json", RECORD_NAME)]  # these hold the wall time
    for name in simulated:
        assert (victim / name).read_bytes() == shipped[name], f"{name} of the rerun differs from the first run"
    new_record, old_record = json.loads((victim / RECORD_NAME).read_text()), json.loads(shipped[RECORD_NAME])
    assert {n: new_record["files"][n] for n in simulated} == {n: old_record["files"][n] for n in simulated}
    assert not (victim / "integrity.json.damaged").exists()
    after = {k: (out / "drops" / f"rho_{k}" / "stop.json").stat().st_mtime_ns for k in before}
    assert after == before, "a drop that was not damaged was rerun"
    assert "Nothing to be done" in snakemake(workdir, "-n").stdout


@pytest.mark.e2e
def test_a_finished_drop_without_a_record_is_refused_naming_it(reduced_run):
    workdir, config = reduced_run
    out = results(workdir, config)
    key = pd.read_csv(out / "campaign" / "densities.csv", dtype={"density_key": str}).density_key[3]
    record = out / "drops" / f"rho_{key}" / RECORD_NAME
    hidden = record.with_name("integrity.json.hidden")
    record.rename(hidden)
    try:
        result = snakemake(workdir, "-n", check=False)
    finally:
        hidden.rename(record)
    assert result.returncode != 0
    said = result.stdout + result.stderr  # Snakemake prints a dry run's errors to stdout
    assert f"1 finished drops have no integrity record (drops/rho_{key} in {config['results_dir']}/)" in said
    assert "`make records CONFIG=<this config>` records them" in said


@pytest.mark.e2e
def test_a_drop_missing_one_output_is_planned_alone(reduced_run):
    workdir, config = reduced_run
    out = results(workdir, config)
    keys = list(pd.read_csv(out / "campaign" / "densities.csv", dtype={"density_key": str}).density_key)
    snapshot = out / "drops" / f"rho_{keys[1]}" / "snapshot_050ms.csv"
    hidden = snapshot.with_name("snapshot_050ms.csv.hidden")
    snapshot.rename(hidden)
    try:
        jobs = planned_jobs(snakemake(workdir, "-n").stdout)
    finally:
        hidden.rename(snapshot)
    assert jobs.get("drop") == 1 and "settle_bed" not in jobs, jobs


@pytest.mark.e2e
def test_a_killed_drop_is_rerun_alone_and_nothing_else_is_lost(reduced_run):
    workdir, config = reduced_run
    out = results(workdir, config)
    keys = list(pd.read_csv(out / "campaign" / "densities.csv", dtype={"density_key": str}).density_key)
    victim = keys[-1]
    before = {k: (out / "drops" / f"rho_{k}" / "stop.json").stat().st_mtime_ns for k in keys if k != victim}
    target = f"{config['results_dir']}/drops/rho_{victim}/stop.json"
    command = [sys.executable, "-m", "snakemake", "--snakefile", str(REPO / "Snakefile"), "--directory",
               str(workdir), "--configfile", str(REDUCED), "-j1", "--force", target]
    log = out / "logs" / "drops" / f"rho_{victim}.log"
    log.unlink()  # the first run's log already holds the line we wait for
    job = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline and "DROP_INTRUDER count" not in (log.read_text() if log.exists() else ""):
        time.sleep(0.5)
    # Only this test's LIGGGHTS: its command line names this run's own log file.
    killed = subprocess.run(["pkill", "-KILL", "-f", f"liggghts -in .* -log {log.resolve()}"]).returncode
    job.wait(timeout=300)
    assert killed == 0, "no LIGGGHTS process found to kill"
    assert job.returncode != 0
    assert not (out / "drops" / f"rho_{victim}" / "stop.json").exists()
    assert not list((out / "drops" / f"rho_{victim}").glob(".drop-*")), "temporary folder left behind"
    # Snakemake plans a missing intermediate only when a target needs it: ask for the drop.
    jobs = planned_jobs(snakemake(workdir, "-n", target).stdout)
    assert jobs == {"drop": 1}, jobs
    snakemake(workdir, "-j2", target)
    snakemake(workdir, "-j2")  # brings the downstream artifacts up to date again
    after = {k: (out / "drops" / f"rho_{k}" / "stop.json").stat().st_mtime_ns for k in before}
    assert after == before, "finished drops were touched"


@pytest.mark.e2e
def test_a_capped_drop_is_recorded_and_kept_or_excluded_by_the_policy(reduced_run, tmp_path):
    """A real drop cut off by the block cap (max_blocks 1): marked capped, counted, and used by the
    models only under `drop.capped_drops: keep`."""
    source, config = reduced_run
    workdir = tmp_path / "work"
    shutil.copytree(source, workdir, symlinks=True)  # the shared run stays as it is for other tests
    out = results(workdir, config)
    keys = list(pd.read_csv(out / "campaign" / "densities.csv", dtype={"density_key": str}).density_key)
    victim = keys[0]
    capped = yaml.safe_load(REDUCED.read_text())
    capped["drop"]["max_blocks"] = 1  # one 50 ms block: no intruder is at rest by then
    policies = {}
    for policy in ("exclude", "keep"):
        capped["drop"]["capped_drops"] = policy
        policies[policy] = tmp_path / f"{policy}.yaml"
        policies[policy].write_text(yaml.safe_dump(capped))
    target = f"{config['results_dir']}/drops/rho_{victim}/stop.json"
    snakemake(workdir, "-j1", "--force", target, configfile=policies["exclude"])
    stop = json.loads((out / "drops" / f"rho_{victim}" / "stop.json").read_text())
    assert (stop["stop_reason"], stop["blocks_run"]) == ("capped", 1)

    # The other drops keep their finished runs (mtime triggers only); the dataset is rebuilt.
    for policy, included in (("exclude", False), ("keep", True)):
        snakemake(workdir, "-j2", "--rerun-triggers", "mtime", "--forcerun", "build_dataset",
                  configfile=policies[policy])
        drops = pd.read_csv(out / "dataset" / "drops.csv", dtype={"density_key": str}).set_index("density_key")
        assert drops.loc[victim, "stop_reason"] == "capped"
        assert bool(drops.loc[victim, "included"]) is included
        assert (drops.drop(index=victim)["stop_reason"] == "slowed").all()
        summary = json.loads((out / "dataset" / "summary.json").read_text())
        assert (summary["capped_drops"], summary["excluded_drops"], summary["capped_policy"]) == \
            (1, 0 if included else 1, policy)
        metrics = json.loads((out / "models" / "window_050ms" / "metrics.json").read_text())
        assert metrics["n_train"] + metrics["n_test"] == len(keys) - (0 if included else 1)
        numbers = (out / "report" / "generated" / "numbers.tex").read_text()
        assert "\\newcommand{\\NCapped}{1}" in numbers
        status = subprocess.run([sys.executable, "-m", "penetration.operations.status", "--configfile", str(policies[policy])],
                                cwd=workdir, capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(REPO / "workflow")})
        assert "1 capped" in status.stdout, status.stdout + status.stderr


@pytest.mark.e2e
def test_make_verify_reruns_a_shipped_drop_bit_identically(reduced_run):
    workdir, _ = reduced_run
    result = subprocess.run([sys.executable, str(REPO / "workflow" / "tools" / "verify.py"), "--configfile",
                             str(REDUCED), "--drops", "1", "--seed", "3", "--jobs", "1"],
                            cwd=workdir, capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "verify: 5 of 5 files identical" in result.stdout, result.stdout
    assert "seed 3" in result.stdout


@pytest.mark.e2e
def test_the_force_network_drops_are_the_drops_themselves_and_reach_the_report(reduced_run):
    workdir, config = reduced_run
    out = results(workdir, config)
    drops = pd.read_csv(out / "dataset" / "drops.csv", dtype={"density_key": str})
    lightest, heaviest = drops.sort_values("density_kg_m3")["density_key"].iloc[[0, -1]]
    summary = json.loads((out / "force_network" / "summary.json").read_text())
    assert summary["keys"] == [lightest, heaviest]
    for key in summary["keys"]:
        record = json.loads((out / "force_network" / f"rho_{key}" / "visual.json").read_text())
        assert record["same_as_drop"] and record["files_differing_from_drop"] == []
        stop = json.loads((out / "drops" / f"rho_{key}" / "stop.json").read_text())
        # A frame every network interval from the release to the drop's last step.
        assert record["frames"] == round(stop["physical_time_s"] / config["visual"]["network_interval_s"]) + 1
        statistics = pd.read_csv(out / "force_network" / f"rho_{key}" / "statistics.csv")
        assert len(statistics) == record["frames"]
        assert statistics["chain_contacts"].iloc[0] == 0 and statistics["chain_contacts"].max() > 0
        assert (statistics["coordination_number"] > 0).all()
        instants = pd.read_csv(out / "force_network" / f"rho_{key}" / "instants.csv.gz")
        assert sorted(instants["instant"].unique()) == ["deepest", "early", "window_end"]
    text = subprocess.run(["pdftotext", str(out / "report" / "report.pdf"), "-"], capture_output=True,
                          text=True, check=True).stdout
    assert "The force network." in text
    assert f"{abs(summary['chain_depth']['pearson_r']):.2f}" in text


@pytest.mark.e2e
def test_make_movie_reruns_only_that_drop_and_its_files_open_in_ovito(reduced_run):
    workdir, config = reduced_run
    out = results(workdir, config)
    key = pd.read_csv(out / "campaign" / "densities.csv", dtype={"density_key": str}).density_key.iloc[0]
    drop_folder = out / "drops" / f"rho_{key}"
    before = {path.name: (path.stat().st_mtime_ns, path.read_bytes()) for path in drop_folder.iterdir()}
    # As `make movie RHO=...` passes it: --config reads a key like 12.500 as the number 12.5.
    request = f"movie={float(key):g}"
    dry = snakemake(workdir, "-n", "--config", request)
    assert planned_jobs(dry.stdout) == {"visual_drop": 1, "movie": 1, "paraview_files": 1, "ovito_screenshot": 1,
                                        "all": 1}, dry.stdout[-2000:]
    snakemake(workdir, "-j2", "--config", request)
    folder = out / "visual" / f"rho_{key}"
    record = json.loads((folder / "visual.json").read_text())
    assert record["same_as_drop"], record["files_differing_from_drop"]
    probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                            "stream=nb_read_frames", "-of", "csv=p=0", str(folder / "movie.mp4")],
                           capture_output=True, text=True, check=True).stdout.strip()
    assert int(probe) == record["frames"] > 10
    pvd = (folder / "paraview" / "grains.pvd").read_text()
    assert pvd.count("<DataSet") == record["frames"]
    assert len(list((folder / "paraview").glob("contacts_*.vtp"))) == record["frames"]
    assert (folder / "ovito.png").stat().st_size > 5_000
    assert "OVITO read" in (out / "logs" / "visual" / f"rho_{key}.ovito.log").read_text()
    after = {path.name: (path.stat().st_mtime_ns, path.read_bytes()) for path in drop_folder.iterdir()}
    assert after == before, "the campaign's drop folder was touched"


@pytest.mark.e2e
def test_a_movie_of_a_density_the_campaign_has_not_is_refused_before_any_job(reduced_run):
    workdir, _ = reduced_run
    result = snakemake(workdir, "-n", "--config", "movie=99.999", check=False)
    assert result.returncode != 0
    assert "movie=99.999: no drop of the campaign has the density key '99.999'" in result.stdout + result.stderr
