"""The visual run of a drop: the same drop again, with the visual dump (in.drop's label
visual_dump: every grain and every pair contact with its force, every N steps), for movies,
ParaView/OVITO files and the force network.

The run takes the drop's own path (the shared free fall first, when the campaign's drops resume
from one, run again here with the dump), so that it is the drop itself and not a chaotic
neighbour of it: its trajectory, blocks and snapshots are compared with the drop's integrity
record and the result is recorded in visual.json. The campaign's drop folder is only read.
"""
from __future__ import annotations

import logging
import tempfile
from pathlib import Path

from penetration.runtime import atomic_path, entry_difference, read_json, read_record, write_json, write_record
from penetration.simulation import dumps, engines, liggghts
from penetration.simulation.steps import drop_stage, steps_of

logger = logging.getLogger("penetration")

# The files of a visual run's folder (results/visual/rho_<key>/), its integrity record last.
VISUAL_FILES = ("grains.dump", "contacts.dump", "trajectory.txt", "visual.json")
# The drop's files that a visual run writes again and must match byte for byte.
COMPARED_FILES = ("trajectory.txt", "blocks.txt", "snapshot_050ms.csv", "snapshot_final.csv")


def every_steps(config: dict, interval_s: float, key: str) -> int:
    """The visual dump's interval in the drops' time steps (ConfigError naming `key` if it is not
    a whole number of them)."""
    return steps_of(interval_s, drop_stage(config)["simulation"]["timestep_s"], key)


def _joined(parts: list[Path], out: Path) -> list[int]:
    """Write the frames of the dump files `parts` (a free fall's, then its drop's) as one file;
    return their steps, checked to rise strictly."""
    steps: list[int] = []
    with atomic_path(out) as tmp, open(tmp, "w") as sink:
        for part in parts:
            text = part.read_text()
            steps.extend(dumps.frame_steps(text, part))
            sink.write(text)
    if any(b <= a for a, b in zip(steps, steps[1:])):
        raise liggghts.LiggghtsError(f"{out}: the visual dump's steps do not rise: {steps[:8]}...")
    return steps


def run(settings: dict, density_kg_m3: float, bed_folder: Path, drop_folder: Path, out_folder: Path,
        interval_s: float, log_path: Path) -> dict:
    """Run the drop of `density_kg_m3` on the bed in `bed_folder` again with the visual dump every
    `interval_s`, into `out_folder` (VISUAL_FILES); compare it with the drop in `drop_folder`.

    settings: the drop rule's (identity.drop_settings). Returns the visual record.
    """
    if engines.engine(settings) != "liggghts":
        raise ValueError("the visual dump is written by LIGGGHTS drops only (simulation.engine: liggghts)")
    bed_folder, drop_folder, out_folder = Path(bed_folder), Path(drop_folder), Path(out_folder)
    drop_record = read_record(drop_folder)
    if drop_record is None:
        raise FileNotFoundError(f"{drop_folder}: no integrity record: the drop is not finished")
    steps = every_steps(settings, interval_s, "visual.interval_s")
    meta = read_json(bed_folder / "bed.json")
    out_folder.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix=".visual-", dir=out_folder) as tmp:
        tmp = Path(tmp)
        parts = {"grains": [], "contacts": []}
        free_fall_folder, free_fall_cpu_s = None, 0.0
        if liggghts.shared_free_fall(settings):
            free_fall_folder = tmp / "free_fall"
            visual = {"every_steps": steps, "grains": tmp / "free_fall.grains", "contacts": tmp / "free_fall.contacts"}
            free_fall_cpu_s = liggghts.free_fall(settings, bed_folder / "bed.restart", bed_folder / "grains.csv", meta,
                                                 free_fall_folder, Path(log_path).with_suffix(".free_fall.log"),
                                                 visual=visual)["cpu_time_s"]
            parts["grains"].append(visual["grains"])
            parts["contacts"].append(visual["contacts"])
        visual = {"every_steps": steps, "grains": tmp / "drop.grains", "contacts": tmp / "drop.contacts"}
        stop = liggghts.drop(settings, density_kg_m3, bed_folder / "bed.restart", bed_folder / "grains.csv", meta,
                             liggghts.drop_outputs(tmp / "drop"), log_path, free_fall_folder=free_fall_folder,
                             visual=visual)
        parts["grains"].append(visual["grains"])
        parts["contacts"].append(visual["contacts"])
        frame_steps = _joined(parts["grains"], out_folder / "grains.dump")
        if _joined(parts["contacts"], out_folder / "contacts.dump") != frame_steps:
            raise liggghts.LiggghtsError("the visual dump's grain and contact frames are at different steps")
        with atomic_path(out_folder / "trajectory.txt") as out:
            out.write_bytes((tmp / "drop" / "trajectory.txt").read_bytes())
        differing = [name for name in COMPARED_FILES
                     if entry_difference(tmp / "drop" / name, drop_record["files"][name]) is not None]
    timestep = drop_stage(settings)["simulation"]["timestep_s"]
    record = {
        "density_kg_m3": float(density_kg_m3),
        "drop_folder": str(drop_folder),
        "interval_s": interval_s,
        "interval_steps": steps,
        "frames": len(frame_steps),
        "first_frame_time_s": frame_steps[0] * timestep,
        "last_frame_time_s": frame_steps[-1] * timestep,
        "timestep_s": timestep,
        "same_as_drop": not differing,
        "files_differing_from_drop": differing,
        "stop_reason": stop["stop_reason"],
        "cpu_time_s": stop["cpu_time_s"],
        # The shared free fall, run again with the dump (0 for drops that fall on their own).
        "free_fall_cpu_time_s": free_fall_cpu_s,
        "wall_time_s": stop["wall_time_s"],
    }
    if differing:
        logger.warning("the visual run differs from the drop in %s: it shows a chaotic neighbour of the drop",
                       ", ".join(differing))
    else:
        logger.info("the visual run is the drop itself: %s byte-identical to the drop's record",
                    ", ".join(COMPARED_FILES))
    write_json(out_folder / "visual.json", record)
    write_record(out_folder, list(VISUAL_FILES), {"frames": len(frame_steps)}, "visual drop job")
    return record
