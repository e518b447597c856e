"""Benchmark: parsing plus features for every finished drop of a results folder.

    .venv/bin/python workflow/tools/bench_features.py [--configfile config.yaml]

Prints the wall time of parsing the raw rows, of the dataset (labels, contact times, features
for every window) and their sum, for the drops found on disk (goal: < 10 s for 100 drops).
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from penetration.analysis import dataset  # noqa: E402
from penetration.analysis import trajectory  # noqa: E402
from penetration.config import load_workflow_config  # noqa: E402
from penetration.runtime import read_json  # noqa: E402


def main(argv=None) -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--configfile", default="config.yaml")
    args = parser.parse_args(argv)
    config = load_workflow_config(args.configfile)
    results = Path(config["results_dir"])
    stops = sorted(results.glob("drops/rho_*/stop.json"))
    keys = [dataset.density_key_of_path(p) for p in stops]
    start = time.perf_counter()
    trajectories = {k: trajectory.read_raw(results / "drops" / f"rho_{k}" / "trajectory.txt",
                                           config["simulation"]["output_interval_s"]) for k in keys}
    parsed = time.perf_counter()
    campaign = pd.DataFrame({"drop_id": range(len(keys)), "density_key": keys})
    drops, features, _ = dataset.build(
        campaign, trajectories, {k: dataset.load_stop(p) for k, p in zip(keys, stops)},
        {0: (pd.read_csv(results / "bed" / "grains.csv"), read_json(results / "bed" / "bed.json"))}, config)
    built = time.perf_counter()
    rows = sum(len(t) for t in trajectories.values())
    print(f"drops: {len(keys)}  trajectory rows: {rows}  windows: {features.window_s.nunique()}")
    print(f"parse: {parsed - start:.2f} s  dataset (labels, contacts, features): {built - parsed:.2f} s  "
          f"total: {built - start:.2f} s")


if __name__ == "__main__":
    main()
