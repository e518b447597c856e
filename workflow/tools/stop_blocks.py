"""What shorter blocks of the stop rule would do to the labels (prints figures, asserts nothing).

A drop runs in blocks of drop.block_time_s (the paper's 50 ms) until a block's mean intruder
speed falls below drop.stop_speed_m_s, so it runs on after its deepest point; shorter blocks stop
it sooner and save steps, but a block may then end while the intruder still creeps down, which
changes its label. The trajectory up to the earlier stop is the same drop, so the effect is
computed from the shipped trajectories: for each block length, where the rule would have stopped
each drop, its depth below y_sup at its lowest point until then, and the steps it would have run.

    .venv/bin/python workflow/tools/stop_blocks.py [--configfile config.yaml] [--blocks-ms 25 10]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from penetration.config import drop_stage, load_workflow_config  # noqa: E402


def stop_time_s(table: pd.DataFrame, block_s: float, stop_speed_m_s: float, output_interval_s: float) -> float:
    """When the stop rule with blocks of block_s would end the drop: after the first block whose
    mean speed (sampled on the rows after its start, up to its end) is below stop_speed_m_s; the
    trajectory's end if none in it is."""
    time, speed = table["time_s"].to_numpy(), np.hypot(table["vx_m_s"], table["vy_m_s"]).to_numpy()
    rows = int(round(block_s / output_interval_s))
    for end in range(rows, len(time), rows):
        if speed[end - rows + 1:end + 1].mean() < stop_speed_m_s:
            return float(time[end])
    return float(time[-1])


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configfile", type=Path, default=Path("config.yaml"))
    parser.add_argument("--blocks-ms", type=float, nargs="+", default=[25.0, 10.0])
    args = parser.parse_args(argv)
    config = drop_stage(load_workflow_config(args.configfile))
    results = Path(config["results_dir"])
    drops = pd.read_csv(results / "dataset" / "drops.csv", dtype={"density_key": str})
    interval, stop_speed = config["simulation"]["output_interval_s"], config["drop"]["stop_speed_m_s"]
    paper_block_s = config["drop"]["block_time_s"]
    tables = {key: pd.read_csv(results / "trajectories" / f"rho_{key}.csv.gz") for key in drops["density_key"]}
    print(f"stop rule on the {len(drops)} shipped drops ({results}/trajectories), stop speed {stop_speed} m/s")
    for block_ms in [paper_block_s * 1e3, *args.blocks_ms]:
        changes, kept_s, run_s = [], [], []
        for row in drops.itertuples():
            table = tables[row.density_key]
            end = stop_time_s(table, block_ms / 1e3, stop_speed, interval)
            depth = row.bed_y_sup_m - table.loc[table["time_s"] <= end, "y_m"].min()
            changes.append(depth - row.penetration_depth_m)
            kept_s.append(end)
            run_s.append(table["time_s"].iloc[-1])
        changes = np.array(changes)
        changed = np.abs(changes) > 1e-9  # drops.csv keeps 10 digits
        print(f"  blocks of {block_ms:g} ms: simulated {sum(kept_s):.2f} s of {sum(run_s):.2f} s "
              f"({100 * (1 - sum(kept_s) / sum(run_s)):.1f} % fewer steps); label changed in {changed.sum()} drops, "
              f"mean {changes.mean() * 1e6:+.0f} um, worst {changes.min() * 1e3:+.3f} mm")


if __name__ == "__main__":
    main()
