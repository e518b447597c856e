"""Benchmark: what the visual dump costs a drop, and what reading and rendering it cost.

    .venv/bin/python workflow/tools/bench_visual.py [--configfile config.yaml] [--key 27.125]
        [--intervals 0.002 0.001]

Runs one shipped drop (the heaviest by default: the longest) as the campaign ran it, then again
with the visual dump at each interval, all in one run on this machine, in a temporary folder
(the campaign's drop is only read). Prints each run's CPU and wall time, the ratio to the plain
run, the dump's size and frames, whether the run is byte-identical to the drop's record, and the
time to read the dump, compute the network statistics, write the ParaView files and render the
movie of the first interval.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from penetration.analysis import force_network  # noqa: E402
from penetration.config import load_workflow_config  # noqa: E402
from penetration.publish import movie, paraview_files  # noqa: E402
from penetration.runtime import entry_difference, read_json, read_record  # noqa: E402
from penetration.simulation import identity, liggghts, visual  # noqa: E402
from penetration.simulation.campaign import campaign_table, pick_density_key  # noqa: E402


def plain_run(settings: dict, density: float, bed: Path, folder: Path) -> dict:
    """The drop as the campaign ran it (with its shared free fall when it has one)."""
    meta = read_json(bed / "bed.json")
    fall = None
    cpu = 0.0
    if liggghts.shared_free_fall(settings):
        fall = folder / "free_fall"
        cpu += liggghts.free_fall(settings, bed / "bed.restart", bed / "grains.csv", meta, fall,
                                  folder / "free_fall.log")["cpu_time_s"]
    stop = liggghts.drop(settings, density, bed / "bed.restart", bed / "grains.csv", meta,
                         liggghts.drop_outputs(folder / "drop"), folder / "drop.log", free_fall_folder=fall)
    return {"cpu_time_s": stop["cpu_time_s"], "free_fall_cpu_time_s": cpu, "wall_time_s": stop["wall_time_s"],
            "folder": folder / "drop"}


def main(argv=None) -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--configfile", default="config.yaml")
    parser.add_argument("--key", help="density key of a shipped drop (default: the heaviest)")
    parser.add_argument("--intervals", type=float, nargs="+", default=[0.002, 0.001])
    args = parser.parse_args(argv)
    config = load_workflow_config(args.configfile)
    results = Path(config["results_dir"])
    keys = list(campaign_table(config["campaign"])["density_key"])
    key = args.key or pick_density_key(keys, "max")
    settings, bed, drop_folder = identity.drop_settings(config), results / "bed", results / "drops" / f"rho_{key}"
    record = read_record(drop_folder)
    print(f"drop rho_{key} ({drop_folder}); every run in one temporary folder, one after the other")
    with tempfile.TemporaryDirectory(prefix="bench-visual-") as tmp:
        tmp = Path(tmp)
        plain = plain_run(settings, float(key), bed, tmp / "plain")
        same = all(entry_difference(plain["folder"] / name, record["files"][name]) is None
                   for name in visual.COMPARED_FILES)
        if plain["free_fall_cpu_time_s"]:
            print(f"the shared free fall before each: {plain['free_fall_cpu_time_s']:.1f} s CPU (a visual run runs it "
                  f"again, with the dump); the times below are the drop's part after it")
        print(f"{'run':>22} {'CPU s':>8} {'wall s':>8} {'CPU ratio':>9} {'frames':>6} {'dump MB':>8} same-as-drop")
        print(f"{'plain (as the campaign)':>22} {plain['cpu_time_s']:8.1f} {plain['wall_time_s']:8.1f} "
              f"{1.0:9.2f} {'':>6} {'':>8} {same}")
        first = None
        for interval in args.intervals:
            folder = tmp / f"visual_{interval:g}"
            seen = visual.run(settings, float(key), bed, drop_folder, folder, interval, tmp / f"visual_{interval:g}.log")
            cpu = seen["cpu_time_s"]
            size = sum((folder / name).stat().st_size for name in ("grains.dump", "contacts.dump")) / 1e6
            print(f"{f'visual every {interval * 1e3:g} ms':>22} {cpu:8.1f} {seen['wall_time_s']:8.1f} "
                  f"{cpu / plain['cpu_time_s']:9.2f} {seen['frames']:6d} {size:8.1f} {seen['same_as_drop']}")
            first = first or (folder, seen)
        folder, seen = first
        start = time.perf_counter()
        frames = force_network.read_visual(folder, seen["timestep_s"])
        read = time.perf_counter()
        force_network.statistics(frames, config["visual"]["loaded_excess_factor"])
        stats = time.perf_counter()
        paraview_files.write(frames, tmp / "paraview", config["visual"]["loaded_excess_factor"])
        written = time.perf_counter()
        meta = read_json(bed / "bed.json")
        movie.render(frames, meta["y_sup_m"], meta["box_x_m"], tmp / f"movie.{movie.movie_format()}",
                     colour_by=config["visual"]["colour_by"])
        rendered = time.perf_counter()
        print(f"{len(frames)} frames: read {read - start:.1f} s, network statistics {stats - read:.1f} s, "
              f"ParaView files {written - stats:.1f} s, movie ({movie.movie_format()}) {rendered - written:.1f} s")


if __name__ == "__main__":
    main()
