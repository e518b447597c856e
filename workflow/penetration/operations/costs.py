"""What the campaign cost: wall and CPU time of the settle and of every drop (issue 11).

Sources, both written by the simulation rules:
- Snakemake's `benchmark:` file of each job (TSV: s, h:m:s, max_rss, ..., cpu_time): the job's
  wall time (s) including Python start-up and parsing, its peak memory (MB) and CPU time (s);
- the stop record of each drop: blocks run, physical time simulated (s), LIGGGHTS's own wall
  time (s, from start to exit of the binary) and, for drops run since 2026-12-21, its CPU time
  (s, user + system, from the kernel when the binary exited). Snakemake's `cpu_time` samples
  every 30 s and misses the last interval of a job, so it reads low for short jobs.
"""
from __future__ import annotations

import math
import re

import numpy as np
import pandas as pd

from penetration.runtime import MalformedFileError

BENCHMARK_COLUMNS = {"s": "job_wall_time_s", "max_rss": "max_rss_MB", "cpu_time": "cpu_time_s"}
COST_COLUMNS = ["density_key", "density_kg_m3", "blocks_run", "physical_time_s", "stop_reason",
                "liggghts_wall_time_s", "liggghts_cpu_time_s", "job_wall_time_s", "cpu_time_s", "max_rss_MB"]


def read_benchmark(path) -> dict[str, float]:
    """The last row of a Snakemake benchmark TSV, as {job_wall_time_s, max_rss_MB, cpu_time_s}."""
    try:
        table = pd.read_csv(path, sep="\t")
    except (pd.errors.EmptyDataError, pd.errors.ParserError) as error:
        raise MalformedFileError(f"{path}: not a Snakemake benchmark table ({error})") from None
    missing = [c for c in BENCHMARK_COLUMNS if c not in table.columns]
    if missing or table.empty:
        raise MalformedFileError(f"{path}: benchmark table lacks {missing or 'rows'}")
    row = table.iloc[-1]
    values = {}
    for column, name in BENCHMARK_COLUMNS.items():
        value = pd.to_numeric(row[column], errors="coerce")  # Snakemake writes NA when it cannot measure
        values[name] = float(value) if pd.notna(value) else math.nan
    return values


def drop_costs(stops: dict[str, dict], benchmarks: dict[str, dict]) -> pd.DataFrame:
    """One row per drop (keyed by density key), sorted by density."""
    rows = []
    for key, stop in stops.items():
        rows.append({
            "density_key": key,
            "density_kg_m3": stop["density_kg_m3"],
            "blocks_run": stop["blocks_run"],
            "physical_time_s": stop["physical_time_s"],
            "stop_reason": stop["stop_reason"],
            "liggghts_wall_time_s": stop["wall_time_s"],
            "liggghts_cpu_time_s": stop.get("cpu_time_s", math.nan),  # absent in older records
            **benchmarks[key],
        })
    return pd.DataFrame(rows, columns=COST_COLUMNS).sort_values("density_kg_m3", ignore_index=True)


def recorded_cpu_time_s(records: list[dict]) -> tuple[float, bool]:
    """The summed CPU time (s) of runs from their records (bed.json, free_fall.json), and whether
    every record holds it: a run made before the records kept it counts with its LIGGGHTS wall
    time, which bounds it (one core)."""
    total = float(sum(record.get("cpu_time_s", record["wall_time_s"]) for record in records))
    return total, all("cpu_time_s" in record for record in records)


def by_stop_time(costs: pd.DataFrame) -> pd.DataFrame:
    """Drops grouped by their stop time: count, density range, mean and max wall time (s)."""
    grouped = costs.groupby("physical_time_s")
    return pd.DataFrame({
        "drops": grouped.size(),
        "density_min_kg_m3": grouped["density_kg_m3"].min(),
        "density_max_kg_m3": grouped["density_kg_m3"].max(),
        "job_wall_time_mean_s": grouped["job_wall_time_s"].mean(),
        "job_wall_time_max_s": grouped["job_wall_time_s"].max(),
    }).reset_index()


def summary(costs: pd.DataFrame, settle_benchmarks: list[dict[str, float]], grain_count: int,
            timestep_s: float, settle_cpu_time_s: float = math.nan, free_fall_cpu_time_s: float = 0.0,
            settle_cpu_time_measured: bool = True, free_fall_cpu_time_measured: bool = True) -> dict:
    """Totals a user plans with: job times, simulated time, cost per simulated second and per atom-step.

    settle_benchmarks: one per settled bed (one for the paper's shared bed); their times add up.
    settle_cpu_time_s, free_fall_cpu_time_s: LIGGGHTS's CPU time (s) of the settles and of the
    shared free falls; with the drops' they make the campaign's CPU time (NaN if any is unknown).
    settle_cpu_time_measured, free_fall_cpu_time_measured: false when the time is a bound (the
    LIGGGHTS wall time of a run made before its record kept the CPU time).
    """
    settle = float(sum(b["job_wall_time_s"] for b in settle_benchmarks))
    total_job = float(costs["job_wall_time_s"].sum())
    total_liggghts = float(costs["liggghts_wall_time_s"].sum())
    simulated = float(costs["physical_time_s"].sum())
    atom_steps = simulated / timestep_s * (grain_count + 1)
    # sum() would skip a drop without a CPU record; a total that misses drops is no total.
    drop_cpu = float(costs["liggghts_cpu_time_s"].to_numpy().sum())
    return {
        "drops": int(len(costs)),
        "beds": len(settle_benchmarks),
        "settle_job_wall_time_s": settle,
        "drop_job_wall_time_total_s": total_job,
        "drop_job_wall_time_mean_s": float(costs["job_wall_time_s"].mean()),
        "drop_job_wall_time_min_s": float(costs["job_wall_time_s"].min()),
        "drop_job_wall_time_max_s": float(costs["job_wall_time_s"].max()),
        "drop_liggghts_wall_time_total_s": total_liggghts,
        # Share of a drop job spent outside LIGGGHTS (Python start-up, checks, parsing, copying).
        "drop_overhead_fraction": (total_job - total_liggghts) / total_job if total_job else math.nan,
        "simulated_time_total_s": simulated,
        "wall_time_per_simulated_second": total_liggghts / simulated if simulated else math.nan,
        "atom_steps_per_second": atom_steps / total_liggghts if total_liggghts else math.nan,
        "max_rss_MB": float(np.nanmax(costs["max_rss_MB"].to_numpy())),
        "serial_total_h": (settle + total_job) / 3600,
        "drop_liggghts_cpu_time_total_s": drop_cpu,
        "free_fall_cpu_time_s": float(free_fall_cpu_time_s),
        "settle_cpu_time_s": float(settle_cpu_time_s),
        "settle_cpu_time_measured": bool(settle_cpu_time_measured),
        "free_fall_cpu_time_measured": bool(free_fall_cpu_time_measured),
        "campaign_cpu_time_min": (drop_cpu + free_fall_cpu_time_s + settle_cpu_time_s) / 60,
    }


def costs_tex(costs: pd.DataFrame, totals: dict) -> str:
    """Macros and the stop-time table of the report's appendix on the campaign's cost."""
    def macro(name, value):
        return f"\\newcommand{{\\{name}}}{{{value}}}\n"

    out = [
        macro("CostDrops", totals["drops"]),
        macro("CostSettleS", f"{totals['settle_job_wall_time_s']:.0f}"),
        macro("CostDropMeanS", f"{totals['drop_job_wall_time_mean_s']:.0f}"),
        macro("CostDropMinS", f"{totals['drop_job_wall_time_min_s']:.0f}"),
        macro("CostDropMaxS", f"{totals['drop_job_wall_time_max_s']:.0f}"),
        macro("CostSerialH", f"{totals['serial_total_h']:.2f}"),
        macro("CostOverheadPercent", f"{100 * totals['drop_overhead_fraction']:.1f}"),
        macro("CostWallPerSimulatedS", f"{totals['wall_time_per_simulated_second']:.0f}"),
        macro("CostAtomStepsPerS", f"{totals['atom_steps_per_second'] / 1e6:.2f}"),
        macro("CostMaxRssMB", f"{totals['max_rss_MB']:.0f}"),
    ]
    cpu_known = math.isfinite(totals.get("campaign_cpu_time_min", math.nan))
    out += [
        f"\\newif\\ifCostCpuKnown\\CostCpuKnown{'true' if cpu_known else 'false'}\n",
        f"\\newif\\ifCostSettleCpuMeasured\\CostSettleCpuMeasured"
        f"{'true' if totals.get('settle_cpu_time_measured') else 'false'}\n",
        f"\\newif\\ifCostFreeFallCpuMeasured\\CostFreeFallCpuMeasured"
        f"{'true' if totals.get('free_fall_cpu_time_measured') else 'false'}\n",
    ]
    if cpu_known:
        out += [
            macro("CostCampaignCpuMin", f"{totals['campaign_cpu_time_min']:.1f}"),
            macro("CostTwoCoresMin", f"{totals['campaign_cpu_time_min'] / 2:.1f}"),
            macro("CostDropCpuMin", f"{totals['drop_liggghts_cpu_time_total_s'] / 60:.1f}"),
            macro("CostFreeFallCpuS", f"{totals['free_fall_cpu_time_s']:.0f}"),
            macro("CostSettleCpuS", f"{totals['settle_cpu_time_s']:.0f}"),
        ]
    rows = [
        f"{r.physical_time_s * 1e3:.0f} & {r.drops} & {r.density_min_kg_m3:.1f}--{r.density_max_kg_m3:.1f} & "
        f"{r.job_wall_time_mean_s:.0f} & {r.job_wall_time_max_s:.0f} \\\\"
        for r in by_stop_time(costs).itertuples(index=False)
    ]
    out += [
        "\\newcommand{\\CostTable}{%\n",
        "\\begin{tabular}{@{}rrcrr@{}}\n\\toprule\n",
        "Stop time (ms) & Drops & $\\rho_\\mathrm{intr}$ (kg/m$^3$) & Mean wall (s) & Max wall (s) \\\\\n\\midrule\n",
        "\n".join(rows) + "\n",
        "\\bottomrule\n\\end{tabular}}\n",
    ]
    return "".join(out)


_LOOP_TIME = re.compile(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", re.M)


def loop_rate(log_text: str) -> dict[str, float]:
    """Totals of the `Loop time` lines of a LIGGGHTS log: seconds, steps, atom-steps, and
    atom-steps per second of LIGGGHTS's own loop (set-up and output excluded)."""
    seconds = steps = atom_steps = 0.0
    procs = 1
    for loop, n_procs, n_steps, n_atoms in _LOOP_TIME.findall(log_text):
        seconds += float(loop)
        steps += int(n_steps)
        atom_steps += int(n_steps) * int(n_atoms)
        procs = int(n_procs)
    return {"loop_time_s": seconds, "steps": steps, "atom_steps": atom_steps, "procs": procs,
            "atom_steps_per_second": atom_steps / seconds if seconds else math.nan}
