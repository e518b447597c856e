"""A study end to end on the reduced bed with the real LIGGGHTS: it runs only its new drops,
reads the campaign's own, grows without rerunning, shares drops with another study, and ends
in its report; `make status` and `make verify` work on it."""
import hashlib
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

from penetration.publish.report import parse_flags, parse_macros, tex_number
from test_workflow import planned_jobs, snakemake

pytestmark = [pytest.mark.integration, pytest.mark.e2e]

REPO = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "PYTHONPATH": str(REPO / "workflow")}


def write_study(folder: Path, name: str, factors: list, **extra) -> Path:
    path = folder / f"{name}.yaml"
    path.write_text(yaml.safe_dump({"description": f"the {name} study", "factors": factors, **extra}))
    return path


def digests(folder: Path) -> dict[str, str]:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir()) if p.is_file()}


@pytest.fixture(scope="module")
def study_run(reduced_run, tmp_path_factory):
    source, config = reduced_run
    # A copy: the other end-to-end tests read the reduced campaign as it is.
    workdir = tmp_path_factory.mktemp("study") / "work"
    shutil.copytree(source, workdir, symlinks=True)
    results = workdir / config["results_dir"]
    campaign_key = pd.read_csv(results / "campaign" / "densities.csv", dtype={"density_key": str})["density_key"][0]
    gap = config["drop"]["gap_m"]
    studies = tmp_path_factory.mktemp("studies")
    path = write_study(studies, "toy_height", [
        {"key": "drop.gap_m", "label": "gap", "values": [gap, gap + 0.004]},
        {"key": "density_kg_m3", "label": "rho", "values": [float(campaign_key), 25.0, 40.0]}],
        analyses=["impact_scaling"])
    campaign_drop = results / "drops" / f"rho_{campaign_key}"
    before = digests(campaign_drop)
    dry = snakemake(workdir, "-n", "--config", f"study={path}")
    snakemake(workdir, "-j2", "--config", f"study={path}")
    return dict(workdir=workdir, config=config, results=results, path=path, studies=studies, gap=gap,
                planned=planned_jobs(dry.stdout + dry.stderr), campaign_key=campaign_key,
                campaign_drop=campaign_drop, before=before)


def test_a_study_runs_only_its_new_drops_and_reads_the_campaigns_own(study_run):
    planned = study_run["planned"]
    assert planned["store_drop"] == 5 and planned["parse_store_trajectory"] == 5, planned
    assert not {"drop", "settle_bed", "store_settle", "parse_trajectory"} & set(planned), planned
    assert digests(study_run["campaign_drop"]) == study_run["before"]
    tree = study_run["results"] / "studies" / "toy_height"
    drops = pd.read_csv(tree / "dataset" / "drops.csv", dtype={"density_key": str})
    assert len(drops) == 6 and drops["in_campaign"].sum() == 1
    shared = drops[drops["in_campaign"]].iloc[0]
    assert shared["drop_folder"] == f"drops/rho_{study_run['campaign_key']}"
    campaign = pd.read_csv(study_run["results"] / "dataset" / "drops.csv", dtype={"density_key": str})
    row = campaign[campaign["density_key"] == study_run["campaign_key"]].iloc[0]
    assert shared["penetration_depth_m"] == row["penetration_depth_m"]
    store = drops[~drops["in_campaign"]]
    assert all((study_run["results"] / folder / "integrity.json").exists() for folder in store["drop_folder"])
    assert set(drops["level_gap"]) == {study_run["gap"], study_run["gap"] + 0.004}


def test_the_study_report_quotes_its_artifacts(study_run):
    tree = study_run["results"] / "studies" / "toy_height"
    assert (tree / "report" / "report.pdf").stat().st_size > 20_000
    for name in ("levels", "scaling", "cells"):
        assert (tree / "figures" / f"{name}.png").stat().st_size > 10_000
    fit = json.loads((tree / "impact_scaling" / "fit.json").read_text())
    numbers = parse_macros((tree / "report" / "generated" / "impact_numbers.tex").read_text())
    assert numbers["ImpactDrops"] == str(fit["n"]) and fit["n"] + fit["reached_floor"] <= 6
    assert numbers["ImpactDensityExponent"] == tex_number(fit["density_ratio_exponent"], 2)
    flags = parse_flags((tree / "report" / "generated" / "study_numbers.tex").read_text())
    assert flags["StudyHasImpactScaling"]
    levels = pd.read_csv(tree / "comparison" / "levels.csv")
    assert set(levels["factor"]) == {"gap", "rho"} and set(levels["window_origin"]) == {"release", "reference_gap"}
    # One cell per included drop (no replicates); each higher-gap cell against the base gap.
    included = pd.read_csv(tree / "dataset" / "drops.csv")
    included = included[included["included"]]
    cells = pd.read_csv(tree / "comparison" / "cells.csv")
    assert cells.groupby("window_origin")["cell"].nunique().to_dict() == {"reference_gap": len(included),
                                                                           "release": len(included)}
    assert (cells["n"] == 1).all()
    assert parse_macros((tree / "report" / "generated" / "study_numbers.tex").read_text())["StudyCells"] == str(len(included))
    differences = pd.read_csv(tree / "comparison" / "cell_differences.csv")
    label = differences[(differences["quantity"] == "penetration_depth_m") & (differences["window_origin"] == "release")]
    paired = included.groupby("level_rho")["level_gap"].nunique().eq(2).sum()
    assert len(label) == paired and set(label["reference_level"]) <= {study_run["gap"]}


def test_a_grown_study_plans_only_its_new_drops(study_run):
    gap = study_run["gap"]
    grown = write_study(study_run["studies"], "toy_height_grown", [
        {"key": "drop.gap_m", "label": "gap", "values": [gap, gap + 0.004]},
        {"key": "density_kg_m3", "label": "rho", "values": [float(study_run["campaign_key"]), 25.0, 40.0, 33.0]}])
    dry = snakemake(study_run["workdir"], "-n", "--config", f"study={grown}")
    planned = planned_jobs(dry.stdout + dry.stderr)
    assert planned["store_drop"] == 2 and "drop" not in planned, planned


def test_a_second_study_that_needs_the_same_drops_runs_none(study_run):
    other = write_study(study_run["studies"], "other_labels", [
        {"key": "density_kg_m3", "label": "density", "values": [25.0, 40.0]},
        {"key": "drop.gap_m", "label": "h", "values": [study_run["gap"] + 0.004]}])
    dry = snakemake(study_run["workdir"], "-n", "--config", f"study={other}")
    planned = planned_jobs(dry.stdout + dry.stderr)
    assert not {"store_drop", "drop", "parse_store_trajectory"} & set(planned), planned
    assert planned["study_dataset"] == 1


def test_status_and_verify_work_on_a_study(study_run):
    workdir, path = study_run["workdir"], study_run["path"]
    configfile = str(REPO / "config" / "reduced.yaml")
    status = subprocess.run([sys.executable, "-m", "penetration.operations.status", "--configfile", configfile,
                             "--study", str(path)], cwd=workdir, capture_output=True, text=True, env=ENV)
    assert status.returncode == 0, status.stderr
    assert "drops: 6 done" in status.stdout and "report up to date" in status.stdout, status.stdout
    verify = subprocess.run([sys.executable, str(REPO / "workflow" / "tools" / "verify.py"), "--configfile", configfile,
                             "--study", str(path), "--drops", "1", "--seed", "5", "--jobs", "1"],
                            cwd=workdir, capture_output=True, text=True)
    assert verify.returncode == 0, verify.stdout + verify.stderr
    assert "verify: 5 of 5 files identical" in verify.stdout, verify.stdout


def test_a_movie_of_a_study_drop_reruns_its_store_drop_identically(study_run):
    results, path = study_run["results"], study_run["path"]
    drops = pd.read_csv(results / "studies" / path.stem / "dataset" / "drops.csv", dtype={"density_key": str})
    row = drops[~drops["in_campaign"]].iloc[0]
    store_drop = results / row["drop_folder"]
    before = digests(store_drop)
    dry = snakemake(study_run["workdir"], "-n", "--config", f"study={path}", f"movie={row['study_key']}")
    assert planned_jobs(dry.stdout)["visual_drop"] == 1 and f"drop_name={store_drop.name}" in dry.stdout
    snakemake(study_run["workdir"], "-j2", "--config", f"study={path}", f"movie={row['study_key']}")
    folder = results / "visual" / store_drop.name
    record = json.loads((folder / "visual.json").read_text())
    assert record["same_as_drop"] and record["drop_folder"].endswith(row["drop_folder"])
    assert record["density_kg_m3"] == row["density_kg_m3"]
    assert (folder / "movie.mp4").stat().st_size > 10_000 and (folder / "ovito.png").stat().st_size > 5_000
    assert digests(store_drop) == before, "the store's drop was touched"
    refused = snakemake(study_run["workdir"], "-n", "--config", f"study={path}", "movie=rho_99.999", check=False)
    assert refused.returncode != 0 and f"movie=rho_99.999: no drop of the study {path.stem} has that key" in (
        refused.stdout + refused.stderr)
