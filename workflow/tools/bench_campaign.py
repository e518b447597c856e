"""Benchmark of the campaign on this machine (`make bench`): prints figures, asserts nothing.

Reads the shipped campaign (settle and drop benchmark files, stop records, the Snakemake log of
the campaign run) and measures anew:
- overhead: one drop as a Snakemake job of the workflow against the same LIGGGHTS command run
  bare, outside it (atom-steps per second of both, and their ratio; goal <= 1.05);
- post-processing: dataset, models, figures and report from the shipped drops (scratch copy);
- the reduced-bed campaign from scratch (what CI runs), with two jobs;
- scaling: one 50 ms block of a drop (rho 45) on every settled bed given (--beds; default the
  reduced and the shipped bed) with 1 and, where liggghts.mpi_ranks exists, 2 MPI ranks:
  LIGGGHTS's loop rate in atom-steps per second, and the projected cost of a drop;
- paths: the per-contact drops (every drop until 2026-12-21) against the fast drops (the Hooke
  table and the shared free fall), the same drops (rho 10, 27.5, 45, the first --path-blocks
  blocks) on the shipped bed, one at a time and two side by side: CPU time per step of each,
  and the campaign's CPU time projected for both from the shipped drops' steps
  (results/benchmarks/drop_costs.csv).
The report goes to stdout and to --out (a text file to commit, with date and machine).

    .venv/bin/python workflow/tools/bench_campaign.py [--skip overhead postprocess reduced]
"""
from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from penetration.operations import costs  # noqa: E402
from penetration.simulation import liggghts  # noqa: E402
from penetration.config import drop_stage, load_schema, load_workflow_config  # noqa: E402
from penetration.runtime import atomic_path, read_json  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
PARTS = ("overhead", "postprocess", "reduced", "scaling", "paths")
# The fast drops, config.yaml's defaults since 2026-12-21 (docs/simulation.md), and the path of
# every drop before, both whatever the config given says.
FAST_PATH = {"liggghts": {"hooke_constants": "per_type_pair"}, "drop": {"shared_free_fall": True}}
PER_CONTACT_PATH = {"liggghts": {"hooke_constants": "per_contact"}, "drop": {"shared_free_fall": False}}


def machine() -> str:
    cpu = "unknown CPU"
    info = Path("/proc/cpuinfo")
    if info.exists():
        match = re.search(r"^model name\s*:\s*(.+)$", info.read_text(), flags=re.M)
        cpu = match.group(1).strip() if match else cpu
    return f"{platform.node()}: {os.cpu_count()} cores, {cpu}, Linux {platform.release()}"


def campaign_wall_time_s(log_path: Path) -> float | None:
    """Snakemake's 'Elapsed time: H:MM:SS.s' at the end of a campaign log."""
    match = re.search(r"Elapsed time: (\d+):(\d\d):(\d\d(?:\.\d+)?)", log_path.read_text())
    if not match:
        return None
    hours, minutes, seconds = match.groups()
    return int(hours) * 3600 + int(minutes) * 60 + float(seconds)


def snakemake(workdir: Path, *args: str, configfile: Path) -> float:
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "snakemake", "--snakefile", str(REPO / "Snakefile"), "--directory",
                    str(workdir), "--configfile", str(configfile), *args], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def scratch_copy(results: Path, workdir: Path, config_path: Path) -> Path:
    """The shipped results in a scratch folder, adopted (file times set) so nothing reruns by itself."""
    shutil.copytree(results, workdir / results, symlinks=True,
                    ignore=shutil.ignore_patterns("reduced", "ensembles", "calibration", "report"))
    snakemake(workdir, "--touch", "-j1", "simulations", configfile=config_path)
    return workdir / results


def shipped_campaign(config: dict, results: Path, campaign_log: Path | None) -> list[str]:
    # Rule campaign_costs already tabulates the campaign's drops (not the extra drops of other
    # studies that live beside them) and their totals.
    table = pd.read_csv(results / "benchmarks" / "drop_costs.csv", dtype={"density_key": str})
    totals = read_json(results / "benchmarks" / "campaign_costs.json")
    bed = read_json(results / "bed" / "bed.json")
    settle = {"job_wall_time_s": totals["settle_job_wall_time_s"]}
    drop_dt = drop_stage(config)["simulation"]["timestep_s"]
    lines = [
        f"shipped campaign ({len(table)} drops, {bed['grain_count']} grains, dt {drop_dt:g} s)",
        f"  settle: {settle['job_wall_time_s']:.0f} s job wall, {bed['wall_time_s']:.0f} s LIGGGHTS, "
        f"{bed['physical_time_s']:.3f} s simulated",
        f"  drop job wall: mean {totals['drop_job_wall_time_mean_s']:.0f} s, min {totals['drop_job_wall_time_min_s']:.0f}, "
        f"max {totals['drop_job_wall_time_max_s']:.0f}; simulated {table['physical_time_s'].mean() * 1e3:.0f} ms "
        f"per drop (min {table['physical_time_s'].min() * 1e3:.0f}, max {table['physical_time_s'].max() * 1e3:.0f})",
        f"  LIGGGHTS: {totals['atom_steps_per_second'] / 1e6:.2f} M atom-steps/s, "
        f"{totals['wall_time_per_simulated_second']:.0f} s wall per simulated s; job time outside LIGGGHTS "
        f"{100 * totals['drop_overhead_fraction']:.1f} %",
        f"  sum of job times (settle + drops): {totals['serial_total_h']:.2f} h",
    ]
    if campaign_log is not None and campaign_log.exists():
        wall = campaign_wall_time_s(campaign_log)
        if wall:
            busy = settle["job_wall_time_s"] + totals["drop_job_wall_time_total_s"]
            lines.append(f"  campaign wall time ({campaign_log.name}): {wall / 60:.1f} min; parallel efficiency "
                         f"(settle + drop job times) / (2 x wall) = {busy / (2 * wall):.3f}")
    return lines


def overhead(config_path: Path, results: Path, key: str) -> list[str]:
    config = load_workflow_config(config_path)
    stop = read_json(results / "drops" / f"rho_{key}" / "stop.json")
    bed = read_json(results / "bed" / "bed.json")
    atom_steps = stop["steps"] * (bed["grain_count"] + 1)
    with tempfile.TemporaryDirectory(prefix="bench-") as work:
        work = Path(work)
        # Bare: the drop deck with the workflow's own arguments, started directly.
        bare = work / "bare"
        bare.mkdir()
        variables = liggghts.drop_variables(config, float(key), results / "bed" / "bed.restart", bed,
                                            (stop["intruder_x0_m"], stop["intruder_y0_m"]), bare)
        variables |= liggghts.write_contact_law(config, float(key), pd.read_csv(results / "bed" / "grains.csv"), bare,
                                                bed_restart=results / "bed" / "bed.restart")
        command = liggghts.deck_command(config["liggghts"]["executable"], liggghts.DECKS_DIR / "in.drop",
                                        variables, bare / "log.liggghts")
        start = time.perf_counter()
        subprocess.run(command, cwd=bare, check=True, stdout=subprocess.DEVNULL)
        bare_s = time.perf_counter() - start
        # Workflow: the same drop as a Snakemake job (start-up, checks, parsing, atomic moves).
        scratch = scratch_copy(results, work / "wf", config_path)
        target = f"{results}/drops/rho_{key}/stop.json"
        job_s = snakemake(work / "wf", "-j1", "--force", target, configfile=config_path)
        identical = (bare / "trajectory.txt").read_bytes() == (scratch / "drops" / f"rho_{key}" / "trajectory.txt").read_bytes()
    return [
        f"overhead, drop rho_{key} ({stop['steps']} steps, {bed['grain_count'] + 1} atoms)",
        f"  bare liggghts: {bare_s:.1f} s = {atom_steps / bare_s / 1e6:.2f} M atom-steps/s",
        f"  workflow job (snakemake --force, incl. start-up): {job_s:.1f} s = {atom_steps / job_s / 1e6:.2f} M atom-steps/s",
        f"  ratio workflow / bare: {job_s / bare_s:.3f} (goal <= 1.05); trajectories identical: {identical}",
    ]


def postprocess(config_path: Path, results: Path) -> list[str]:
    with tempfile.TemporaryDirectory(prefix="bench-") as work:
        work = Path(work)
        scratch_copy(results, work, config_path)
        wall = snakemake(work, "-j2", "--forcerun", "build_dataset", configfile=config_path)
    return [f"post-processing (dataset, models, figures, report from finished drops, -j2): {wall:.0f} s"]


def reduced() -> list[str]:
    config_path = REPO / "config" / "reduced.yaml"
    config = load_workflow_config(config_path)
    with tempfile.TemporaryDirectory(prefix="bench-") as work:
        wall = snakemake(Path(work), "-j2", configfile=config_path)
    return [f"reduced bed from scratch ({config['bed']['grain_count']} grains, {config['campaign']['size']} drops, "
            f"-j2, what CI runs once): {wall:.0f} s"]


def scaling(config_path: Path, beds: list[tuple[Path, Path]], ranks: list[int]) -> list[str]:
    """One block of a drop per (bed, ranks); beds are (bed folder, config file that made it)."""
    lines = ["scaling (one 50 ms block of a rho 45 drop; loop rate of LIGGGHTS itself)"]
    shipped = pd.read_csv(Path(load_workflow_config(config_path)["results_dir"]) / "benchmarks" / "drop_costs.csv")
    mean_simulated_s = float(shipped["physical_time_s"].mean())
    for bed_dir, bed_config in beds:
        meta = read_json(bed_dir / "bed.json")
        for n in ranks:
            config = load_workflow_config(bed_config)
            config["drop"]["max_blocks"] = 1
            if n > 1:
                # mpi_ranks has no schema default (absent = serial): ask the schema, not the config.
                if "mpi_ranks" not in load_schema()["properties"]["liggghts"]["properties"]:
                    lines.append(f"  {meta['grain_count']} grains, {n} ranks: liggghts.mpi_ranks not supported here")
                    continue
                config["liggghts"]["mpi_ranks"] = n
            with tempfile.TemporaryDirectory(prefix="bench-") as work:
                log = Path(work) / "drop.log"
                stop = liggghts.drop(config, 45.0, bed_dir / "bed.restart", bed_dir / "grains.csv", meta,
                                     liggghts.drop_outputs(Path(work) / "out"), log)
                rate = costs.loop_rate(log.read_text())
            per_simulated_s = rate["loop_time_s"] / stop["physical_time_s"]
            lines.append(f"  {meta['grain_count']:>6} grains, {n} rank{'s' if n > 1 else ' '}: "
                         f"{rate['atom_steps_per_second'] / 1e6:6.2f} M atom-steps/s, {per_simulated_s:6.0f} s per "
                         f"simulated s, a drop of {mean_simulated_s * 1e3:.0f} ms ~ {per_simulated_s * mean_simulated_s / 60:.1f} min")
    return lines


def _child_cpu_s() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _drops_cpu_per_step(configs: dict, densities, bed: Path, meta: dict, work: Path, fall_folder: Path,
                        at_once: int) -> dict[str, float]:
    """CPU time per step (s) of each path's drops at `densities`, run by `at_once` threads side by
    side, each running every drop of the list (one path at a time, the paths in turn)."""
    import threading
    per_step = {}
    for path, config in configs.items():
        steps = []

        def run(lane: int) -> None:
            for rho in densities:
                name = f"{path}_{lane}_{rho:g}"
                stop = liggghts.drop(config, rho, bed / "bed.restart", bed / "grains.csv", meta,
                                     liggghts.drop_outputs(work / name), work / f"{name}.log",
                                     free_fall_folder=fall_folder if liggghts.shared_free_fall(config) else None)
                # Steps LIGGGHTS ran for this drop (a fast one from the free fall's end).
                steps.append(stop["steps"] - stop.get("shared_free_fall_steps", 0))
        before = _child_cpu_s()
        lanes = [threading.Thread(target=run, args=(lane,)) for lane in range(at_once)]
        for lane in lanes:
            lane.start()
        for lane in lanes:
            lane.join()
        if len(steps) != at_once * len(densities):
            raise RuntimeError(f"paths: {path}: {at_once * len(densities) - len(steps)} drops failed (see above)")
        per_step[path] = (_child_cpu_s() - before) / sum(steps)
    return per_step


def paths(config_path: Path, results: Path, blocks: int, densities=(10.0, 27.5, 45.0)) -> list[str]:
    """The per-contact path (every drop until 2026-12-21) against the fast path on the same drops,
    one drop at a time and two side by side (as -j2 runs them)."""
    bed = results / "bed"
    meta = read_json(bed / "bed.json")
    costs_table = pd.read_csv(results / "benchmarks" / "drop_costs.csv", dtype={"density_key": str})
    configs = {"per-contact": load_workflow_config(config_path, overrides=PER_CONTACT_PATH),
               "fast": load_workflow_config(config_path, overrides=FAST_PATH)}
    for path, config in configs.items():
        config["drop"]["max_blocks"] = max(blocks, 2) if liggghts.shared_free_fall(config) else blocks
    with tempfile.TemporaryDirectory(prefix="bench-") as work:
        work = Path(work)
        before = _child_cpu_s()
        fall = liggghts.free_fall(configs["fast"], bed / "bed.restart", bed / "grains.csv", meta, work / "fall",
                                  work / "fall.log")
        fall_cpu = _child_cpu_s() - before
        alone = _drops_cpu_per_step(configs, densities, bed, meta, work / "alone", work / "fall", 1)
        side_by_side = _drops_cpu_per_step(configs, densities, bed, meta, work / "pairs", work / "fall", 2)
    dt = drop_stage(configs["fast"])["simulation"]["timestep_s"]
    campaign_steps = int(round((costs_table["physical_time_s"] / dt).sum()))
    drops = len(costs_table)
    settle_cpu, _ = costs.recorded_cpu_time_s([meta])

    def campaign_min(path: str, per_step: dict) -> float:
        if path == "fast":
            return ((campaign_steps - drops * fall["steps"]) * per_step[path] + fall_cpu + settle_cpu) / 60
        return (campaign_steps * per_step[path] + settle_cpu) / 60

    lines = [f"paths: the same drops (rho {', '.join(f'{r:g}' for r in densities)}; the first {blocks} blocks), "
             f"per-contact (hooke, each drop's own fall) and fast (Hooke table + shared free fall), in turn",
             f"  shared free fall: {fall['steps']} steps ({fall['physical_time_s'] * 1e3:.1f} ms; first contact possible at "
             f"{fall['first_contact_time_s'] * 1e3:.1f} ms), {fall_cpu:.0f} s CPU, once instead of in each of {drops} drops"]
    for label, per_step in (("one drop at a time", alone), ("two side by side (-j2)", side_by_side)):
        lines += [f"  {label}: CPU per step per-contact {per_step['per-contact'] * 1e3:.3f} ms, fast "
                  f"{per_step['fast'] * 1e3:.3f} ms: {per_step['per-contact'] / per_step['fast']:.2f}x; campaign "
                  f"({drops} drops, {campaign_steps / 1e6:.2f} M steps, settle {settle_cpu / 60:.1f} min): per-contact "
                  f"{campaign_min('per-contact', per_step):.0f} CPU-min, fast {campaign_min('fast', per_step):.0f} CPU-min"]
    lines.append(f"  two side by side cost {side_by_side['fast'] / alone['fast']:.2f}x (fast) and "
                 f"{side_by_side['per-contact'] / alone['per-contact']:.2f}x (per-contact) the CPU per step of one alone")
    return lines


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description="benchmark the campaign on this machine")
    parser.add_argument("--configfile", type=Path, default=Path("config.yaml"))
    parser.add_argument("--campaign-log", type=Path, default=None,
                        help="Snakemake log of the campaign run (default: newest results/logs/campaign-*.log)")
    parser.add_argument("--density-key", default=None, help="drop for the overhead run (default: median cost)")
    parser.add_argument("--skip", nargs="*", default=[], choices=PARTS)
    parser.add_argument("--out", type=Path, default=None, help="also write the report here")
    parser.add_argument("--beds", nargs="*", default=None, metavar="BED_DIR=CONFIG",
                        help="settled beds for the scaling part (default: the reduced one, if present, and the shipped one)")
    parser.add_argument("--ranks", nargs="+", type=int, default=[1, 2])
    parser.add_argument("--path-blocks", type=int, default=2, help="blocks of each drop of the paths part")
    args = parser.parse_args(argv)
    config = load_workflow_config(args.configfile)
    results = Path(config["results_dir"])
    log = args.campaign_log or max((results / "logs").glob("campaign-*.log"), default=None,
                                   key=lambda p: p.stat().st_mtime)
    lines = [f"bench_campaign {datetime.datetime.now().isoformat(timespec='seconds')} on {machine()}",
             f"  load average at start: {os.getloadavg()[0]:.2f}"]
    lines += shipped_campaign(config, results, log)
    print("\n".join(lines), flush=True)

    def part(name, run):
        if name in args.skip:
            return
        new = run()
        print("\n".join(new), flush=True)
        lines.extend(new)

    if args.density_key is None:
        table = pd.read_csv(results / "benchmarks" / "drop_costs.csv", dtype={"density_key": str})
        median = table["cpu_time_s"].median()
        args.density_key = table.loc[(table["cpu_time_s"] - median).abs().idxmin(), "density_key"]
    part("overhead", lambda: overhead(args.configfile, results, args.density_key))
    part("postprocess", lambda: postprocess(args.configfile, results))
    part("reduced", reduced)
    if args.beds is None:
        reduced_config = REPO / "config" / "reduced.yaml"
        reduced_bed = Path(load_workflow_config(reduced_config)["results_dir"]) / "bed"
        beds = ([(reduced_bed, reduced_config)] if (reduced_bed / "bed.json").exists() else []) + \
            [(results / "bed", args.configfile)]
    else:
        beds = [(Path(b), Path(c)) for b, _, c in (item.partition("=") for item in args.beds)]
    part("scaling", lambda: scaling(args.configfile, beds, args.ranks))
    part("paths", lambda: paths(args.configfile, results, args.path_blocks))
    lines.append(f"  load average at end: {os.getloadavg()[0]:.2f}")
    print(lines[-1])
    if args.out:
        with atomic_path(args.out) as tmp:
            tmp.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
