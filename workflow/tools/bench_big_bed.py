"""Benchmark (prints figures, not a test): what the big bed (config/big.yaml) costs, on 1 and N ranks.

Settling or dropping on 27 000 grains takes the better part of an hour here, so both are
measured over a short stretch of simulated time and the figures are per simulated ms:

- settle: the big bed's own settle (insertion of all grains, then free fall) for
  --settle-ms of simulated time, through liggghts.settle with bed.max_settle_time_s cut down
  (the cap error it then raises is expected). Falling grains are cheaper per step than a
  packed bed, so the late settle costs more per ms than this.
- drop: a stand-in packed bed of the same size, the shipped settled 2700-grain bed
  (results/bed/grains.csv) tiled N_TILES times side by side (27 000 grains, 1.0 m wide),
  turned into a restart file, then a drop of --drop-ms through liggghts.drop. The same drop
  on the shipped bed itself gives the per-atom reference.

Wall time and CPU time (LIGGGHTS and mpirun, from getrusage) are printed for each run, with
the load average: on a shared machine wall times are upper bounds.

    .venv/bin/python workflow/tools/bench_big_bed.py --ranks 1 2
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "workflow"))

import pandas as pd  # noqa: E402

from penetration.simulation import liggghts  # noqa: E402
from penetration.config import load_workflow_config  # noqa: E402

N_TILES = 10


def children_cpu_s() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def timed(run):
    wall, cpu = time.perf_counter(), children_cpu_s()
    error = None
    try:
        run()
    except liggghts.LiggghtsError as exc:
        error = str(exc)
    return time.perf_counter() - wall, children_cpu_s() - cpu, error


def loop_time(log: Path) -> tuple[float, int, int]:
    """Sum of LIGGGHTS 'Loop time' lines: seconds, steps, atoms of the last."""
    seconds, steps, atoms = 0.0, 0, 0
    for line in log.read_text().splitlines():
        if line.startswith("Loop time of"):
            parts = line.split()
            seconds += float(parts[3])
            steps += int(parts[8])
            atoms = int(parts[11])
    return seconds, steps, atoms


def tiled_restart(grains: pd.DataFrame, box_y: float, box_z_half: float, density: float, folder: Path) -> tuple[Path, pd.DataFrame]:
    """The settled bed repeated N_TILES times in x, as a LIGGGHTS restart (atoms at rest)."""
    width = 0.1
    tiles = pd.concat([grains.assign(x_m=grains.x_m + k * width) for k in range(N_TILES)], ignore_index=True)
    tiles["id"] = range(1, len(tiles) + 1)
    data = folder / "tiled.data"
    lines = ["LIGGGHTS data file: settled bed tiled side by side", "", f"{len(tiles)} atoms", "2 atom types", "",
             f"0.0 {N_TILES * width!r} xlo xhi", f"0.0 {box_y!r} ylo yhi", f"{-box_z_half!r} {box_z_half!r} zlo zhi",
             "", "Atoms", ""]
    lines += [f"{row.id} 1 {2 * row.radius_m!r} {density!r} {row.x_m!r} {row.y_m!r} 0.0" for row in tiles.itertuples()]
    data.write_text("\n".join(lines) + "\n")
    deck = folder / "in.tile"
    restart = folder / "tiled.restart"
    deck.write_text("atom_style granular\natom_modify map array\nboundary f f f\nnewton off\n"
                    "communicate single vel yes\nunits si\n"
                    f"read_data {data}\nwrite_restart {restart}\n")
    liggghts.run_deck("liggghts", deck, {}, folder / "tile.log", folder)
    return restart, tiles


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--settle-ms", type=float, default=10.0)
    parser.add_argument("--drop-ms", type=float, default=10.0)
    parser.add_argument("--density", type=float, default=30.0, help="intruder density of the drop, kg/m^3")
    args = parser.parse_args()
    print(f"load average at start: {os.getloadavg()}")
    big = load_workflow_config(REPO / "config" / "big.yaml")
    shipped = REPO / "results" / "bed"
    grains = pd.read_csv(shipped / "grains.csv")
    shipped_meta = json.loads((shipped / "bed.json").read_text())
    rows = []
    with tempfile.TemporaryDirectory(prefix="bench-big-") as tmp:
        tmp = Path(tmp)
        default = load_workflow_config(REPO / "config.yaml")
        restart, tiles = tiled_restart(grains, default["bed"]["box_y_m"], default["bed"]["box_z_half_m"],
                                       default["bed"]["grain_density_kg_m3"], tmp)
        tiled_meta = liggghts.bed_metadata(tiles, N_TILES * 0.1)
        for ranks in args.ranks:
            # Settle: the big bed's own, cut short by its cap.
            settle_cfg = load_workflow_config(REPO / "config" / "big.yaml", overrides={
                "liggghts": {"mpi_ranks": ranks},
                "bed": {"max_settle_time_s": args.settle_ms / 1000, "check_interval_s": args.settle_ms / 1000}})
            out = tmp / f"settle-{ranks}"
            out.mkdir()
            log = out / "settle.log"
            wall, cpu, error = timed(lambda: liggghts.settle(settle_cfg, out / "bed.restart", out / "grains.csv",
                                                             out / "bed.json", log))
            if error and "max_settle_time_s" not in error:
                raise SystemExit(error)
            loop, steps, atoms = loop_time(log)
            rows.append(dict(stage="settle (big bed, falling grains)", ranks=ranks, atoms=atoms, steps=steps,
                             wall_s=wall, cpu_s=cpu, loop_s=loop))
            # Drop: on the tiled stand-in and, for the per-atom reference, on the shipped bed.
            for name, bed_restart, bed_grains, meta, box_x in (
                    ("drop (tiled 27 000-grain bed)", restart, tiles, tiled_meta | {"grain_count": len(tiles)},
                     N_TILES * 0.1),
                    ("drop (shipped 2700-grain bed)", shipped / "bed.restart", grains, shipped_meta, 0.1)):
                drop_cfg = load_workflow_config(REPO / "config.yaml", overrides={
                    "liggghts": {"mpi_ranks": ranks},
                    "bed": {"box_x_m": box_x, "grain_count": len(bed_grains)},
                    # One block of drop_ms, so with its own fall (a shared one needs two blocks);
                    # the intruder over the middle of a tile, as on the shipped bed.
                    "drop": {"block_time_s": args.drop_ms / 1000, "max_blocks": 1, "snapshot_time_s": args.drop_ms / 1000,
                             "shared_free_fall": False,
                             "intruder_x0_m": box_x / 2 + 0.05 if box_x > 0.1 else None},
                    "features": {"windows_s": [args.drop_ms / 1000], "main_window_s": args.drop_ms / 1000}})
                out = tmp / f"drop-{ranks}-{len(bed_grains)}"
                grains_csv = out / "grains.csv"
                out.mkdir()
                bed_grains[["id", "x_m", "y_m", "radius_m"]].to_csv(grains_csv, index=False)
                outputs = liggghts.drop_outputs(out)
                log = out / "drop.log"
                wall, cpu, error = timed(lambda: liggghts.drop(drop_cfg, args.density, bed_restart, grains_csv, meta,
                                                               outputs, log))
                if error:
                    raise SystemExit(error)
                loop, steps, atoms = loop_time(log)
                rows.append(dict(stage=name, ranks=ranks, atoms=atoms, steps=steps, wall_s=wall, cpu_s=cpu,
                                 loop_s=loop))
    table = pd.DataFrame(rows)
    table["sim_ms"] = table.steps * big["simulation"]["timestep_s"] * 1000
    table["wall_s_per_sim_ms"] = table.wall_s / table.sim_ms
    table["cpu_s_per_sim_ms"] = table.cpu_s / table.sim_ms
    table["atom_steps_per_wall_s"] = table.atoms * table.steps / table.loop_s
    pd.set_option("display.width", 200)
    print(table.round(3).to_string(index=False))
    print(f"load average at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
