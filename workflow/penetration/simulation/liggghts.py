"""Running LIGGGHTS decks from config values: the settle stage and the drop stage.

Values reach the decks only through `-var NAME VALUE` arguments built here from config.yaml,
so no number is written twice. LIGGGHTS runs in a private temporary folder next to the
outputs; artifacts are moved into place only after the run and its checks succeed, so a failed
or killed run leaves nothing that looks complete.
"""
from __future__ import annotations

import contextlib
import ctypes
import logging
import math
import os
import shutil
import signal
import subprocess
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from penetration.simulation import contact_table, dumps, restart_types
from penetration.simulation.identity import ABSENT_MEANS
from penetration.simulation.records import DROP_OUTPUT_NAMES, write_bed_record, write_drop_record
from penetration.simulation.steps import drop_stage, step_counts
from penetration.runtime import (RECORD_NAME, SET_ASIDE_RECORD_NAME, atomic_path, check_against_record, read_csv,
                                 read_json, write_json, write_record)

DECKS_DIR = Path(__file__).resolve().parents[3] / "decks"


class LiggghtsError(RuntimeError):
    """LIGGGHTS failed, or its output failed a check; the message carries the cause."""


def is_prime(n: int) -> bool:
    if n < 2:
        return False
    return all(n % k for k in range(2, math.isqrt(n) + 1))


def primes_from(start: int, count: int) -> list[int]:
    """The first `count` primes >= start (LIGGGHTS wants seeds that are primes > 10000)."""
    found, n = [], max(start, 10007)
    while len(found) < count:
        if is_prime(n):
            found.append(n)
        n += 1
    return found


def size_class_radii(bed: dict) -> np.ndarray:
    """Radii of the discrete size classes (m): equally spaced across mean*(1 +- spread)/2.

    LIGGGHTS 3.8 has no continuous radius distribution; `size_classes` equally likely classes
    at the centres of equal bins approximate the uniform distribution of the paper.
    """
    mean_r = bed["grain_diameter_mean_m"] / 2
    spread = bed["grain_diameter_relative_spread"]
    n = bed["size_classes"]
    if n == 1 or spread == 0:
        return np.array([mean_r])
    edges = np.linspace(mean_r * (1 - spread), mean_r * (1 + spread), n + 1)
    return 0.5 * (edges[:-1] + edges[1:])


def insertion_region(bed: dict) -> dict[str, float]:
    """The settle deck's insertion region (m): clear of the walls by a little more than the
    largest grain radius, from the bottom up to bed.insert_height_m."""
    margin = float(size_class_radii(bed).max()) * 1.01
    return {"insert_xlo": margin, "insert_xhi": bed["box_x_m"] - margin,
            "insert_ylo": margin, "insert_yhi": bed["insert_height_m"]}


def insertion_seed(bed: dict) -> int:
    """Seed of fix insert/pack: the first prime >= bed.seed."""
    return primes_from(bed["seed"], 1)[0]


def size_classes_deck(bed: dict) -> str:
    """LIGGGHTS commands defining the grain templates and their number-based distribution."""
    radii = size_class_radii(bed)
    # LIGGGHTS refuses a template seed equal to the insertion's: start above it (for a prime
    # bed.seed that is bed.seed + 1, so the shipped bed's seeds are unchanged).
    seeds = primes_from(insertion_seed(bed) + 1, len(radii) + 1)
    lines = ["# Generated from config.yaml by penetration/simulation/liggghts.py: grain size classes."]
    for k, (radius, seed) in enumerate(zip(radii, seeds), start=1):
        lines.append(
            f"fix grain_class{k} all particletemplate/sphere {seed} atom_type 1 "
            f"density constant {bed['grain_density_kg_m3']!r} radius constant {float(radius)!r}"
        )
    fraction = 1.0 / len(radii)
    parts = " ".join(f"grain_class{k} {fraction!r}" for k in range(1, len(radii) + 1))
    lines.append(f"fix grain_sizes all particledistribution/discrete/numberbased {seeds[-1]} {len(radii)} {parts}")
    return "\n".join(lines) + "\n"


# liggghts.hooke_constants -> the contact-law deck common.in includes.
CONTACT_LAW_DECKS = {"per_contact": DECKS_DIR / "contact_hooke.in", "per_type_pair": DECKS_DIR / "contact_hooke_table.in"}


def hooke_constants(config: dict) -> str:
    """per_contact (LIGGGHTS's `hooke` derives them at every contact and step) or per_type_pair
    (a table per pair of atom types, computed once by contact_table.py, for `hooke/stiffness`)."""
    return config.get("liggghts", {}).get("hooke_constants", ABSENT_MEANS["liggghts.hooke_constants"])


def common_variables(config: dict) -> dict[str, object]:
    mat, sim, bed = config["material"], config["simulation"], config["bed"]
    return {
        "common_file": DECKS_DIR / "common.in",
        # The settle always derives the constants per contact (its bed has two atom types).
        "contact_law_file": CONTACT_LAW_DECKS["per_contact"],
        "box_x": bed["box_x_m"],
        "skin": sim["neighbor_skin_m"],
        "youngs_modulus": mat["youngs_modulus_Pa"],
        "poisson_ratio": mat["poisson_ratio"],
        "restitution": mat["restitution"],
        "friction": mat["friction"],
        "characteristic_velocity": mat["characteristic_velocity_m_s"],
        "timestep": sim["timestep_s"],
        "gravity": sim["gravity_m_s2"],
        "check_steps": step_counts(config)["check_steps"],
        "rayleigh_limit": sim["timestep_limit_rayleigh_fraction"],
        "hertz_limit": sim["timestep_limit_hertz_fraction"],
    }


@dataclass
class RunResult:
    log_text: str
    wall_time_s: float
    # LIGGGHTS's CPU time, user + system, from the kernel when the binary exited (with mpirun:
    # of all its ranks). Snakemake's benchmark samples CPU every 30 s and misses the last interval.
    cpu_time_s: float


class Interrupted(BaseException):
    """SIGTERM, SIGINT or SIGHUP received while LIGGGHTS runs (the message names the signal)."""


# Snakemake stops a job with SIGTERM, Ctrl-C sends SIGINT, a closed terminal SIGHUP: all alike.
INTERRUPTING_SIGNALS = (signal.SIGTERM, signal.SIGINT, signal.SIGHUP)


@contextlib.contextmanager
def _terminate_raises():
    """Turn SIGTERM, SIGINT and SIGHUP into Interrupted, so that the cleanup in run_deck runs."""
    if threading.current_thread() is not threading.main_thread():
        # Only the main thread may set handlers (a caller may run drops in threads).
        yield
        return

    def handler(signum, frame):
        raise Interrupted(f"interrupted by {signal.Signals(signum).name}")
    previous = {number: signal.signal(number, handler) for number in INTERRUPTING_SIGNALS}
    try:
        yield
    finally:
        for number, old in previous.items():
            signal.signal(number, old)


def _die_with_parent() -> None:
    """In the child: ask Linux to SIGKILL LIGGGHTS if this runner dies, even by SIGKILL."""
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except OSError:
        pass


_PROGRESS_MARKERS = ("SETTLE_CHECK", "SETTLE_STAGE", "DROP_BLOCK", "DROP_STOP")


def _wait_reporting_progress(process: subprocess.Popen, log_path: Path, start: float,
                             poll_s: float = 0.2) -> int:
    """Wait for LIGGGHTS; echo each progress line of its log, with the wall time, to our logger."""
    logger = logging.getLogger("penetration")
    offset = 0
    process.last_progress = "before its first block"
    process.cpu_time_s = math.nan
    while True:
        # wait4 rather than Popen.wait: it also returns the child's CPU time (with its reaped
        # children, the ranks under mpirun); Popen then knows the return code and waits no more.
        pid, status, usage = os.wait4(process.pid, os.WNOHANG)
        if pid:
            process.returncode = os.waitstatus_to_exitcode(status)
            process.cpu_time_s = usage.ru_utime + usage.ru_stime
        else:
            time.sleep(poll_s)
        returncode = process.returncode
        if log_path.exists():
            with open(log_path, errors="replace") as stream:
                stream.seek(offset)
                chunk = stream.read()
            # Only whole lines; a partial last line is read again next time.
            complete = chunk[: chunk.rfind("\n") + 1]
            offset += len(complete.encode())
            for name, fields in dumps.markers(complete):
                if name in _PROGRESS_MARKERS:
                    text = " ".join(f"{k} {v}" if k != "value" else v for k, v in fields.items())
                    logger.info("%s %s wall %.0f s", name, text, time.perf_counter() - start)
                    process.last_progress = f"after {name} {text}"
        if returncode is not None:
            return returncode


def _snapshot_decks(deck: Path, variables: dict[str, object], workdir: Path) -> tuple[Path, dict[str, object]]:
    """Copy the deck and the deck files it includes into the run's folder and point LIGGGHTS there.

    LIGGGHTS reads its input line by line while it runs: a deck edited during a campaign (a
    `git checkout`, say) would otherwise be read from the old offset in the new file, and fail
    or, worse, run a mixture of both versions.
    """
    workdir = Path(workdir)
    copies = {}
    for path in [Path(deck), *(v for v in variables.values() if isinstance(v, Path) and v.is_relative_to(DECKS_DIR))]:
        if path not in copies:
            # decks/in.drop -> deck.in.drop, decks/lammps/in.drop -> deck.lammps.in.drop
            parts = path.relative_to(DECKS_DIR).parts if path.is_relative_to(DECKS_DIR) else (path.name,)
            copies[path] = workdir / f"deck.{'.'.join(parts)}"
            shutil.copyfile(path, copies[path])
    return copies[Path(deck)], {k: copies.get(v, v) if isinstance(v, Path) else v for k, v in variables.items()}


def mpi_ranks(config: dict) -> int:
    """liggghts.mpi_ranks, 1 (a plain serial run) when the key is absent."""
    return int(config.get("liggghts", {}).get("mpi_ranks", 1))


def launch(config: dict) -> tuple[list[str], dict[str, object]]:
    """Command prefix and extra deck variables for liggghts.mpi_ranks ranks.

    One rank is exactly the plain serial command and deck (px defaults to 1 in the decks), so
    results stay bit-identical to those of a serial run. N > 1 runs `mpirun -np N` with the box
    split into N slabs in x (processors N 1 1); the numbers then differ by round-off.
    """
    settings = config.get("liggghts", {})
    executable = settings.get("executable", "liggghts")
    ranks = mpi_ranks(config)
    if ranks == 1:
        return [executable], {}
    mpirun = settings.get("mpirun", "mpirun")
    if shutil.which(mpirun) is None:
        raise LiggghtsError(f"config key 'liggghts.mpirun': MPI launcher {mpirun!r} not found, needed for "
                            f"liggghts.mpi_ranks = {ranks} (Debian's openmpi-bin installs mpirun)")
    return [mpirun, "-np", str(ranks), executable], {"px": ranks}


def _child_environment(mpi: bool) -> dict[str, str]:
    """Environment of LIGGGHTS (or of mpirun): ours, less Slurm's and PMI's variables.

    Serial: LIGGGHTS is a singleton MPI process; inside an `srun` step (how the Slurm executor
    runs a job) Open MPI takes it for a direct launch and aborts in MPI_Init unless Slurm's PMI
    is set up. MPI: the Slurm executor keeps only the job's identity variables, and mpirun,
    seeing SLURM_JOB_ID without SLURM_NODELIST, aborts; without any it starts the ranks on
    this node, the node the job was given (the rules ask for one node; see cluster.py).
    """
    env = {k: v for k, v in os.environ.items() if not k.startswith(("SLURM_", "PMI_", "PMIX_"))}
    if mpi:
        # Open MPI's mpirun refuses root without these (the CI and this sandbox run as root).
        if os.geteuid() == 0:
            env |= {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1"}
        # Each mpirun would bind its ranks to cores 0..N-1, so two runs side by side would share
        # cores and leave the rest idle; a site that wants binding sets the variable itself.
        env.setdefault("OMPI_MCA_hwloc_base_binding_policy", "none")
        # Ranks that spin while waiting for each other stall when the cores are shared (another
        # run, -j2 with 2 ranks on 2 cores): on this 2-core machine under a load of 6, 2 ranks
        # took 4.9x the serial wall time per step, 1.4x with yielding. Free cores lose nothing.
        env.setdefault("OMPI_MCA_mpi_yield_when_idle", "1")
    return env


def _last_message(screen_text: str) -> str:
    """Last line of screen output that says something (mpirun closes its messages with dashes)."""
    lines = [line.strip() for line in screen_text.splitlines() if line.strip().strip("-")]
    return lines[-1] if lines else "(no output)"


def run_deck(executable: str | list[str], deck: Path, variables: dict[str, object], log_path: Path,
             workdir: Path) -> RunResult:
    """Run one deck; raise LiggghtsError with LIGGGHTS's last ERROR line on failure.

    executable: the LIGGGHTS binary, or a whole launch command (see `launch`).
    Arguments go to LIGGGHTS as a list (no shell), so no config value is ever parsed by a shell.
    """
    command = [executable] if isinstance(executable, str) else list(executable)
    if shutil.which(command[-1]) is None:
        package = "lammps" if Path(command[-1]).name == "lmp" else "liggghts"
        raise LiggghtsError(f"executable {command[-1]!r} not found (install Debian's {package!r}: make setup)")
    deck, variables = _snapshot_decks(deck, variables, workdir)
    args = deck_command(command, deck, variables, log_path)
    screen_path = log_path.with_suffix(log_path.suffix + ".screen")
    start = time.perf_counter()
    # stdbuf keeps the error text when LIGGGHTS aborts through MPI with stdout on a file.
    stdbuf = ["stdbuf", "-o0", "-e0"] if shutil.which("stdbuf") else []
    with open(screen_path, "w") as screen, _terminate_raises():
        process = subprocess.Popen(stdbuf + args, cwd=workdir, stdout=screen, stderr=subprocess.STDOUT,
                                   env=_child_environment(mpi=len(command) > 1),
                                   start_new_session=True, preexec_fn=_die_with_parent)
        try:
            returncode = _wait_reporting_progress(process, log_path, start)
        except BaseException as interruption:
            # Interrupted (a signal, see _terminate_raises): take LIGGGHTS down with us, and say
            # where the run was, so that the log shows an interruption, not a silent end.
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
            what = str(interruption) if isinstance(interruption, Interrupted) else type(interruption).__name__
            logging.getLogger("penetration").error("%s %s of %s (%s)", what,
                                                   getattr(process, "last_progress", ""), deck.name, log_path)
            raise
    wall = time.perf_counter() - start
    log_text = log_path.read_text(errors="replace") if log_path.exists() else ""
    screen_text = screen_path.read_text(errors="replace")
    error = dumps.last_error(log_text) or dumps.last_error(screen_text)
    if returncode != 0 or error:
        detail = error or _last_message(screen_text)
        raise LiggghtsError(f"{Path(command[-1]).name} failed on {deck.name} (exit code {returncode}): {detail}; see {log_path}"
                            f"{disk_hint(log_path.parent)}")
    return RunResult(log_text=log_text, wall_time_s=wall, cpu_time_s=process.cpu_time_s)


# Below this much free space a LIGGGHTS run that ended early most likely ran out of disk.
LOW_DISK_BYTES = 16 * 2**20


def disk_hint(path: Path) -> str:
    """'; no space left on device: <path>' when the file system of `path` is (nearly) full."""
    try:
        free = shutil.disk_usage(path).free
    except OSError:
        return ""
    return f"; no space left on device: {path} ({free / 2**20:.1f} MiB free)" if free < LOW_DISK_BYTES else ""


def _marker(log_text: str, name: str, log_path: Path) -> dict[str, str]:
    found = [fields for marker, fields in dumps.markers(log_text) if marker == name]
    if not found:
        raise LiggghtsError(f"{log_path}: LIGGGHTS finished without printing {name}{disk_hint(log_path.parent)}")
    return found[-1]


def check_in_plane(z_extent_m: float, what: str, log_path: Path) -> None:
    """Refuse a run whose spheres left the plane z = 0 (decks/common.in: nothing holds them
    there but the symmetry of the forces, so a contact law or wall with a z part would)."""
    if z_extent_m != 0.0:
        raise LiggghtsError(f"{what}: the spheres' z spread over {z_extent_m!r} m, not 0: the run left the "
                            f"plane z = 0 (quasi-2D); see {log_path}")


def clear_stale_run_folders(outdir: Path, prefix: str) -> list[Path]:
    """Remove the private run folders (.drop-*, .settle-*) that killed runs left in `outdir`.

    Snakemake runs at most one job per output folder at a time (its lock), so any such folder
    found when a job starts belongs to a run that died (SIGKILL leaves no time to clean up).
    """
    stale = [folder for folder in Path(outdir).glob(f"{prefix}*") if folder.is_dir()]
    for folder in stale:
        shutil.rmtree(folder, ignore_errors=True)
    return stale


def start_run_folder(outdir: Path, log_path: Path, prefix: str) -> None:
    """Before a job's run: its output folder and its log's exist, no private run folder of a killed
    run (`prefix`*) is left in it, and the record of what it will replace is gone."""
    Path(outdir).mkdir(parents=True, exist_ok=True)
    Path(log_path).parent.mkdir(parents=True, exist_ok=True)
    clear_stale_run_folders(Path(outdir), prefix)
    clear_records(Path(outdir))


def clear_records(outdir: Path) -> None:
    """Remove the integrity record of an earlier run in `outdir` (or the one a plan set aside as
    damaged): this run replaces the files it described, and writes its own record last."""
    for name in (RECORD_NAME, SET_ASIDE_RECORD_NAME):
        (outdir / name).unlink(missing_ok=True)


def _timestep_fractions(log_text: str, config: dict, log_path: Path) -> dict[str, float]:
    """Largest dt / Rayleigh time and dt / Hertz time that fix check/timestep/gran reported;
    LiggghtsError if either exceeded its limit (simulation.timestep_limit_*_fraction), since a
    result with too large a step must not look valid."""
    rayleigh, hertz = 0.0, 0.0
    for table in dumps.thermo_tables(log_text):
        # thermo prints f_dtcheck[1] and f_dtcheck[2] as two columns both headed "dtcheck[".
        first = next((i for i, c in enumerate(table.columns) if c.startswith("dtcheck")), None)
        if first is not None and first + 1 < table.shape[1]:
            rayleigh = max(rayleigh, float(table.iloc[:, first].max()))
            hertz = max(hertz, float(table.iloc[:, first + 1].max()))
    sim = config["simulation"]
    for name, value, limit in (("Rayleigh", rayleigh, sim["timestep_limit_rayleigh_fraction"]),
                               ("Hertz", hertz, sim["timestep_limit_hertz_fraction"])):
        if value > limit:
            raise LiggghtsError(f"time step {sim['timestep_s']} s reached {100 * value:.1f} % of the {name} time "
                                f"(limit {100 * limit:.0f} %, simulation.timestep_limit_{name.lower()}_fraction); "
                                f"see {log_path}")
    return {"timestep_rayleigh_fraction_max": rayleigh, "timestep_hertz_fraction_max": hertz}


def bed_metadata(grains: pd.DataFrame, box_x_m: float) -> dict[str, float]:
    """Surface height and packing fraction of a settled bed (grains: x_m, y_m, radius_m).

    y_sup is the highest grain top of the whole bed, max(y + r): with the intruder released
    R + 1 mm above it, this is the definition that gives the paper's ~26 ms contact time
    (mean-surface definitions give 7-17 ms; shared LIGGGHTS notes). The packing fraction is the
    area fraction of grains whose centres lie in the band [0.2, 0.8] * y_sup, away from the
    bottom wall and the rough top.
    """
    tops = grains["y_m"] + grains["radius_m"]
    y_sup = float(tops.max())
    lo, hi = 0.2 * y_sup, 0.8 * y_sup
    band = grains[(grains["y_m"] >= lo) & (grains["y_m"] < hi)]
    packing = float(np.sum(np.pi * band["radius_m"] ** 2) / (box_x_m * (hi - lo)))
    return {
        "y_sup_m": y_sup,
        "y_top_centre_m": float(grains["y_m"].max()),
        "packing_fraction": packing,
        "grain_count": int(len(grains)),
        "grain_radius_min_m": float(grains["radius_m"].min()),
        "grain_radius_max_m": float(grains["radius_m"].max()),
    }


def settle(config: dict, restart_out: Path, grains_out: Path, meta_out: Path, log_path: Path) -> dict:
    """Insert and settle the bed; write restart, grain snapshot and metadata."""
    bed = config["bed"]

    def insert(tmp: Path) -> dict[str, object]:
        (tmp / "size_classes.in").write_text(size_classes_deck(bed))
        return {"box_y": bed["box_y_m"], "box_z_half": bed["box_z_half_m"], **insertion_region(bed),
                "grain_count": bed["grain_count"], "seed_insert": insertion_seed(bed),
                "size_classes_file": tmp / "size_classes.in"}
    return _settle(config, DECKS_DIR / "in.settle", insert, restart_out, grains_out, meta_out, log_path)


def settle_data(config: dict, data_text: str, restart_out: Path, grains_out: Path, meta_out: Path, log_path: Path,
                extra) -> dict:
    """Bring the grains of a LIGGGHTS data file (data_text: bed_data_text) to rest by the settle's
    criteria (decks/in.import_bed): a bed another engine settled, read by LIGGGHTS; its meta
    gets extra(settled dump frame)."""
    def read(tmp: Path) -> dict[str, object]:
        (tmp / "bed.data").write_text(data_text)
        return {"bed_data_file": tmp / "bed.data"}
    return _settle(config, DECKS_DIR / "in.import_bed", read, restart_out, grains_out, meta_out, log_path, extra)


def bed_data_text(frame: pd.DataFrame, config: dict) -> str:
    """A LIGGGHTS data file (atom_style granular) of a bed's grains (frame: id radius x y vx vy
    omegaz, SI), every number with all its digits: type 1 (the settle's grain type), the grain
    density, z = 0, then the velocities and spins (only omega_z is not 0 in the plane)."""
    bed = config["bed"]
    density = bed["grain_density_kg_m3"]
    lines = ["LIGGGHTS data file: the grains of a bed (penetration/simulation/liggghts.py)", "",
             f"{len(frame)} atoms", "2 atom types", "",
             f"0.0 {bed['box_x_m']!r} xlo xhi", f"0.0 {bed['box_y_m']!r} ylo yhi",
             f"{-bed['box_z_half_m']!r} {bed['box_z_half_m']!r} zlo zhi", "", "Atoms", ""]
    lines += [f"{int(row.id)} 1 {float(2 * row.radius)!r} {float(density)!r} {float(row.x)!r} {float(row.y)!r} 0.0"
              for row in frame.itertuples()]
    lines += ["", "Velocities", ""]
    lines += [f"{int(row.id)} {float(row.vx)!r} {float(row.vy)!r} 0.0 0.0 0.0 {float(row.omegaz)!r}"
              for row in frame.itertuples()]
    return "\n".join(lines) + "\n"


def _settle(config: dict, deck: Path, bed_variables, restart_out: Path, grains_out: Path, meta_out: Path,
            log_path: Path, extra=lambda settled: {}) -> dict:
    """Run a settle deck (in.settle, in.import_bed), check its two KE stages, and write the bed's
    restart, grains table and metadata, then their record. bed_variables(tmp): the deck's own
    variables (files written into tmp)."""
    bed = config["bed"]
    counts = step_counts(config)
    outdir = Path(restart_out).parent
    start_run_folder(outdir, log_path, ".settle-")
    with tempfile.TemporaryDirectory(prefix=".settle-", dir=outdir) as tmp:
        tmp = Path(tmp).resolve()
        command, mpi_variables = launch(config)
        variables = common_variables(config) | bed_variables(tmp) | {
            "check_steps": counts["settle_check_steps"],
            "max_checks": counts["settle_max_checks"],
            "ke_paper": bed["ke_threshold_paper_J"],
            "ke_rest": bed["ke_threshold_rest_J"],
            "restart_file": tmp / "bed.restart",
            "snapshot_file": tmp / "grains.dump",
        } | mpi_variables
        result = run_deck(command, deck, variables, Path(log_path).resolve(), tmp)
        found = dict(dumps.markers(result.log_text))
        if "SETTLE_CAP_REACHED" in found:
            raise LiggghtsError(
                f"settle reached bed.max_settle_time_s = {bed['max_settle_time_s']} s before KE fell below "
                f"the threshold ({found['SETTLE_CAP_REACHED']}); see {log_path}")
        inserted = int(_marker(result.log_text, "SETTLE_INSERTED", log_path)["atoms"])
        if inserted != bed["grain_count"]:
            raise LiggghtsError(f"only {inserted} of {bed['grain_count']} grains fit in the insertion region")
        _marker(result.log_text, "SETTLE_STAGE", log_path)
        stages = [f for m, f in dumps.markers(result.log_text) if m == "SETTLE_STAGE"]
        done = _marker(result.log_text, "SETTLE_DONE", log_path)
        (_, frame), = dumps.read_dump_frames(tmp / "grains.dump")
        grains = dumps.snapshot_table(frame)
        if len(grains) != bed["grain_count"]:
            raise LiggghtsError(f"settled bed has {len(grains)} grains, expected {bed['grain_count']}")
        check_in_plane(float(frame["z"].max() - frame["z"].min()), "settle", log_path)
        speeds = np.hypot(frame["vx"], frame["vy"])
        meta = bed_metadata(grains, bed["box_x_m"]) | _timestep_fractions(result.log_text, config, log_path) | {
            "kinetic_energy_J": float(stages[-1]["ke"]),
            "kinetic_energy_paper_stage_J": float(stages[0]["ke"]),
            "steps_to_paper_criterion": int(stages[0]["step"]),
            "steps": int(done["step"]),
            "physical_time_s": int(done["step"]) * config["simulation"]["timestep_s"],
            "max_grain_speed_m_s": float(speeds.max()),
            "wall_time_s": result.wall_time_s,
            "cpu_time_s": result.cpu_time_s,
            "liggghts_version": dumps.liggghts_version(result.log_text),
            "box_x_m": bed["box_x_m"],
            "box_y_m": bed["box_y_m"],
            "timestep_s": config["simulation"]["timestep_s"],
            "size_class_radii_m": [float(r) for r in size_class_radii(bed)],
        } | extra(frame)
        with atomic_path(grains_out) as out:
            grains[["id", "x_m", "y_m", "radius_m"]].to_csv(out, index=False, float_format="%.9g")
        with atomic_path(restart_out) as out:
            shutil.copyfile(tmp / "bed.restart", out)
        write_json(meta_out, meta)
        # Last: the record of what the settle wrote, checked by every later reader.
        write_bed_record(outdir)
    return meta


def intruder_release_point(config: dict, bed_meta: dict) -> tuple[float, float]:
    """Release point (x0, y0) of the intruder centre, m."""
    drop, bed = config["drop"], config["bed"]
    x0 = drop.get("intruder_x0_m")
    x0 = bed["box_x_m"] / 2 if x0 is None else x0
    if drop["placement"] == "gap":
        y0 = bed_meta["y_sup_m"] + drop["intruder_radius_m"] + drop["gap_m"]
    else:
        y0 = drop["absolute_y0_m"]
    return float(x0), float(y0)


def check_release_point(grains: pd.DataFrame, x0: float, y0: float, radius: float, box_y: float) -> None:
    """Refuse a release point where the intruder would overlap a grain or leave the box."""
    gaps = np.hypot(grains["x_m"] - x0, grains["y_m"] - y0) - grains["radius_m"] - radius
    worst = int(np.argmin(gaps))
    if gaps.iloc[worst] <= 0:
        raise LiggghtsError(
            f"intruder released at ({x0:.6f}, {y0:.6f}) m overlaps grain id {int(grains['id'].iloc[worst])} "
            f"by {-gaps.iloc[worst]:.3e} m; raise drop.gap_m or use placement: gap")
    if y0 + radius > box_y:
        raise LiggghtsError(f"intruder released at y0 = {y0} m does not fit below the box top {box_y} m")


def drop_outputs(folder: Path) -> dict[str, Path]:
    """The output paths of a drop written into `folder` (for runs outside Snakemake)."""
    return {key: Path(folder) / name for key, name in DROP_OUTPUT_NAMES.items()}


def drop_variables(config: dict, density_kg_m3: float, restart: Path, bed_meta: dict,
                   release_point: tuple[float, float], outdir: Path) -> dict[str, object]:
    """The -var values of the drop deck; its output files go to outdir."""
    config = drop_stage(config)
    counts = step_counts(config)
    dropcfg = config["drop"]
    x0, y0 = release_point
    outdir = Path(outdir)
    return common_variables(config) | {
        "restart_file": Path(restart).resolve(),
        "y_sup": repr(bed_meta["y_sup_m"]),
        "intruder_x0": repr(x0),
        "intruder_y0": repr(y0),
        "intruder_diameter": repr(2 * dropcfg["intruder_radius_m"]),
        "intruder_density": repr(float(density_kg_m3)),
        "output_steps": counts["output_steps"],
        "samples_per_block": counts["samples_per_block"],
        "block_steps": counts["block_steps"],
        "max_blocks": dropcfg["max_blocks"],
        "stop_speed": dropcfg["stop_speed_m_s"],
        "trajectory_file": outdir / "trajectory.txt",
        "blocks_file": outdir / "blocks.txt",
        "snapshot_file": outdir / "snapshots.dump",
        "snapshot_steps": counts["snapshot_steps"],
        "final_snapshot_file": outdir / "final.dump",
        "atom_types_file": outdir / "atom_types.in",
        "intruder_type": 2,
        "stage": 0,
    }


def write_contact_law(config: dict, density_kg_m3: float, grains: pd.DataFrame, workdir: Path,
                      bed_restart: Path | None) -> dict[str, object]:
    """Write the drop's contact-law files into its run folder; return the -var values they need.

    per_contact: the bed's restart as it is (grains 1, intruder 2). per_type_pair: a copy of the
    bed's restart with room for the table's atom types (restart_types.py) and the grains retyped
    by size class, and the table of this drop's intruder density. bed_restart: None when the run
    starts from a shared free fall's restart, which has its atom types already.
    """
    workdir = Path(workdir)
    if hooke_constants(config) == "per_contact":
        (workdir / "atom_types.in").write_text("# Per-contact constants: the restart's own atom types.\n")
        return {}
    radii = size_class_radii(config["bed"])
    types = contact_table.atom_type_count(len(radii))
    variables = {"contact_law_file": CONTACT_LAW_DECKS["per_type_pair"], "contact_table_file": workdir / "contact_table.in",
                 "intruder_type": types - 1, "wall_type": types}
    (workdir / "contact_table.in").write_text(contact_table.drop_table_deck(config, radii, density_kg_m3))
    if bed_restart is not None:
        restart_types.with_atom_types(bed_restart, workdir / "bed.types.restart", types)
        grain_types = contact_table.grain_types(grains["radius_m"], radii)
        (workdir / "atom_types.in").write_text(
            "\n".join(contact_table.grain_type_commands(grains["id"], grain_types)) + "\n")
        variables["restart_file"] = workdir / "bed.types.restart"
    return variables


# The files of a shared free fall (drop.shared_free_fall), in its folder <bed>/free_falls/<digest>/.
FREE_FALL_FILES = ("free_fall.restart", "trajectory.txt", "free_fall.json")
# The shared free fall ends this long before the earliest first contact the bed's geometry allows,
# so that grains that creep during the fall (~0.1 mm) cannot meet the intruder before it ends.
FREE_FALL_MARGIN_S = 1e-3
# Rows of the shared free fall farther than this from y0 - g t^2 / 2 mean a contact (m).
FREE_FALL_TOLERANCE_M = 1e-9


def shared_free_fall(config: dict) -> bool:
    """drop.shared_free_fall: the fall before the first contact is run once per bed and release
    point, and every drop resumes from its restart (absent: each drop falls on its own)."""
    return bool(config["drop"].get("shared_free_fall", ABSENT_MEANS["drop.shared_free_fall"]))


def first_contact_time_s(grains: pd.DataFrame, release_point: tuple[float, float], radius_m: float,
                         gravity_m_s2: float) -> float:
    """When an intruder falling straight down from release_point would first touch a grain of
    the bed as settled (grains: x_m, y_m, radius_m)."""
    x0, y0 = release_point
    reach = radius_m + grains["radius_m"].to_numpy(float)
    dx = grains["x_m"].to_numpy(float) - x0
    below = np.abs(dx) < reach
    if not below.any():
        return math.inf
    touch_y = float(np.max(grains["y_m"].to_numpy(float)[below] + np.sqrt(reach[below] ** 2 - dx[below] ** 2)))
    return math.sqrt(2.0 * max(y0 - touch_y, 0.0) / gravity_m_s2)


def free_fall_steps(config: dict, grains: pd.DataFrame, release_point: tuple[float, float]) -> int:
    """The step the shared free fall ends at: the last trajectory row FREE_FALL_MARGIN_S before
    the first contact, inside the first block and before the 50 ms snapshot; LiggghtsError if the
    fall is too short to share."""
    config = drop_stage(config)
    counts, sim = step_counts(config), config["simulation"]
    contact_s = first_contact_time_s(grains, release_point, config["drop"]["intruder_radius_m"], sim["gravity_m_s2"])
    rows = int(min(contact_s - FREE_FALL_MARGIN_S, 1e9) / sim["output_interval_s"])
    steps = min(rows * counts["output_steps"], counts["block_steps"], counts["snapshot_steps"] - counts["output_steps"])
    if steps < counts["output_steps"]:
        raise LiggghtsError(f"config key 'drop.shared_free_fall': the intruder meets the bed {1e3 * contact_s:.3g} ms "
                            f"after its release, too soon to share its fall; set it false")
    return steps


def raw_rows(trajectory: Path) -> np.ndarray:
    """The rows (step, time, x, y, vx, vy, omega) of a raw trajectory file (in.drop's)."""
    return np.array([line.split() for line in Path(trajectory).read_text().splitlines()
                     if line[:1].isdigit()], dtype=float)


def free_fall(config: dict, restart: Path, grains_csv: Path, bed_meta: dict, folder: Path, log_path: Path,
              visual: dict | None = None) -> dict:
    """Run the fall of the intruder up to free_fall_steps (in.drop stage 1) and write its restart,
    its trajectory rows and free_fall.json into `folder`, then its integrity record.

    The intruder has the grains' density here: until the first contact its mass does nothing,
    and each drop resuming from the restart gives it its own (stage 2). visual: as for drop.
    """
    config = drop_stage(config)
    counts, sim = step_counts(config), config["simulation"]
    check_against_record(restart)
    grains = read_csv(grains_csv)
    x0, y0 = intruder_release_point(config, bed_meta)
    check_release_point(grains, x0, y0, config["drop"]["intruder_radius_m"], config["bed"]["box_y_m"])
    steps = free_fall_steps(config, grains, (x0, y0))
    folder = Path(folder)
    start_run_folder(folder, log_path, ".free_fall-")
    density = config["bed"]["grain_density_kg_m3"]
    with tempfile.TemporaryDirectory(prefix=".free_fall-", dir=folder) as tmp:
        tmp = Path(tmp).resolve()
        command, mpi_variables = launch(config)
        variables = (drop_variables(config, density, restart, bed_meta, (x0, y0), tmp)
                     | write_contact_law(config, density, grains, tmp, bed_restart=restart) | mpi_variables
                     | {"stage": 1, "free_fall_steps": steps, "free_fall_restart_file": tmp / "free_fall.restart"})
        if visual is not None:
            variables |= visual_variables(visual["every_steps"], tmp)
        result = run_deck(command, DECKS_DIR / "in.drop", variables, Path(log_path).resolve(), tmp)
        _marker(result.log_text, "DROP_FREE_FALL", log_path)
        check_in_plane(float(_marker(result.log_text, "DROP_DONE", log_path)["z_extent"]), "free fall", log_path)
        rows = raw_rows(tmp / "trajectory.txt")
        fall = y0 - 0.5 * sim["gravity_m_s2"] * rows[:, 1] ** 2
        if rows[-1, 0] != steps or np.abs(rows[:, 3] - fall).max() > FREE_FALL_TOLERANCE_M:
            raise LiggghtsError(f"the shared free fall left free fall before step {steps} (a contact?); see {log_path}")
        # Sum of the block-mean samples (every trajectory row after t = 0) the fall contributes.
        speed_sum = float(np.hypot(rows[1:, 4], rows[1:, 5]).sum())
        if speed_sum / counts["samples_per_block"] < config["drop"]["stop_speed_m_s"]:
            raise LiggghtsError(f"config key 'drop.shared_free_fall': the free fall alone does not put the first block's "
                                f"mean speed above drop.stop_speed_m_s, so the first block could end the drop; set it false")
        meta = {"steps": steps, "physical_time_s": steps * sim["timestep_s"], "intruder_x0_m": x0, "intruder_y0_m": y0,
                "first_contact_time_s": first_contact_time_s(grains, (x0, y0), config["drop"]["intruder_radius_m"],
                                                             sim["gravity_m_s2"]),
                "speed_sample_sum_m_s": speed_sum, "wall_time_s": result.wall_time_s, "cpu_time_s": result.cpu_time_s,
                "liggghts_version": dumps.liggghts_version(result.log_text)}
        for name in ("free_fall.restart", "trajectory.txt"):
            with atomic_path(folder / name) as out:
                shutil.copyfile(tmp / name, out)
        _keep_visual_dumps(visual, tmp)
        write_json(folder / "free_fall.json", meta)
        write_record(folder, list(FREE_FALL_FILES), {"steps": steps}, "free fall job")
    return meta


def deck_command(executable: str | list[str], deck: Path, variables: dict[str, object], log_path: Path) -> list[str]:
    """The LIGGGHTS argument list (no shell) of one deck run; executable may be a whole launch
    command (`mpirun -np N liggghts`, see launch)."""
    args = ([executable] if isinstance(executable, str) else list(executable)) + ["-in", str(deck), "-log", str(log_path)]
    for name, value in variables.items():
        args += ["-var", name, str(value)]
    return args


# The visual dump (in.drop's label visual_dump): its files in the run folder, by the keys of `visual`.
VISUAL_DUMP_NAMES = {"grains": "visual_grains.dump", "contacts": "visual_contacts.dump"}


def visual_variables(every_steps: int, workdir: Path) -> dict[str, object]:
    """The -var values of the visual dump: every `every_steps` steps, into the run folder."""
    if every_steps < 1:
        raise ValueError(f"visual dump every {every_steps} steps: must be at least 1")
    return {"visual_steps": every_steps,
            "visual_grains_file": Path(workdir) / VISUAL_DUMP_NAMES["grains"],
            "visual_contacts_file": Path(workdir) / VISUAL_DUMP_NAMES["contacts"]}


def _keep_visual_dumps(visual: dict | None, workdir: Path) -> None:
    """Copy the visual dump's files out of the run folder to the paths `visual` names."""
    for key, name in VISUAL_DUMP_NAMES.items() if visual is not None else ():
        with atomic_path(visual[key]) as out:
            shutil.copyfile(Path(workdir) / name, out)


def drop(config: dict, density_kg_m3: float, restart: Path, grains_csv: Path, bed_meta: dict,
         outputs: dict[str, Path], log_path: Path, free_fall_folder: Path | None = None,
         visual: dict | None = None) -> dict:
    """Drop the intruder of one density; write raw trajectory rows, block speeds, snapshots, stop record.

    outputs: trajectory, blocks, stop, snapshot_mid, snapshot_final, in one folder under the
    names of DROP_OUTPUT_NAMES (drop_outputs), which the folder's integrity record lists. Runs
    with the drops' time step (simulation.drop_timestep_s, see steps.drop_stage).
    free_fall_folder: the shared free fall (drop.shared_free_fall) the drop resumes from; its rows
    become the first rows of the drop's trajectory.
    visual: {"every_steps": N, "grains": path, "contacts": path}: also write the visual dump
    (grains, and contacts with their forces, every N steps) to those paths (simulation/visual.py).
    """
    if {key: Path(path) for key, path in outputs.items()} != drop_outputs(Path(outputs["stop"]).parent):
        raise ValueError(f"drop outputs {outputs} are not {DROP_OUTPUT_NAMES} in one folder")
    config = drop_stage(config)
    dropcfg = config["drop"]
    counts = step_counts(config)
    radius = dropcfg["intruder_radius_m"]
    # The bed as its settle recorded it: LIGGGHTS would read a changed restart without a word.
    check_against_record(restart)
    grains = read_csv(grains_csv)
    x0, y0 = intruder_release_point(config, bed_meta)
    check_release_point(grains, x0, y0, radius, config["bed"]["box_y_m"])
    if shared_free_fall(config) != (free_fall_folder is not None):
        raise ValueError("a drop resumes from a free fall exactly when drop.shared_free_fall is set")
    fall = _resumable_free_fall(free_fall_folder, (x0, y0)) if free_fall_folder is not None else None
    outdir = Path(outputs["stop"]).parent
    start_run_folder(outdir, log_path, ".drop-")
    with tempfile.TemporaryDirectory(prefix=".drop-", dir=outdir) as tmp:
        tmp = Path(tmp).resolve()
        command, mpi_variables = launch(config)
        variables = drop_variables(config, density_kg_m3, restart, bed_meta, (x0, y0), tmp)
        if fall is None:
            variables |= write_contact_law(config, density_kg_m3, grains, tmp, bed_restart=restart)
        else:
            variables |= write_contact_law(config, density_kg_m3, grains, tmp, bed_restart=None) | {
                "stage": 2, "restart_file": Path(free_fall_folder).resolve() / "free_fall.restart",
                "first_block_rest_steps": counts["block_steps"] - fall["steps"]}
        if visual is not None:
            variables |= visual_variables(visual["every_steps"], tmp)
        result = run_deck(command, DECKS_DIR / "in.drop", variables | mpi_variables,
                          Path(log_path).resolve(), tmp)
        if fall is not None:
            _join_free_fall(Path(free_fall_folder), tmp, counts)
        check_in_plane(float(_marker(result.log_text, "DROP_DONE", log_path)["z_extent"]),
                       f"drop rho = {density_kg_m3:g} kg/m^3", log_path)
        extra = _timestep_fractions(result.log_text, config, log_path) | {
            "liggghts_version": dumps.liggghts_version(result.log_text)}
        if fall is not None:
            extra["shared_free_fall_steps"] = fall["steps"]
        # Before finish_drop, whose integrity record marks the folder complete.
        _keep_visual_dumps(visual, tmp)
        record = finish_drop(result, tmp, outputs, config, density_kg_m3, (x0, y0), bed_meta, log_path, extra)
    return record


def finish_drop(result: RunResult, workdir: Path, outputs: dict[str, Path], config: dict, density_kg_m3: float,
                release_point: tuple[float, float], bed_meta: dict, log_path: Path, extra: dict) -> dict:
    """The end of a drop run of either engine (in its run folder `workdir`): check its markers,
    the intruder's mass and the snapshots, write its files to `outputs` (the integrity record
    last, whose presence means every output is complete and which every later reader checks the
    outputs against) and return its stop record, with the engine's own fields `extra`.
    config: the drop stage's (steps.drop_stage)."""
    counts, radius = step_counts(config), config["drop"]["intruder_radius_m"]
    intruder = _marker(result.log_text, "DROP_INTRUDER", log_path)
    stop = _marker(result.log_text, "DROP_STOP", log_path)
    expected_mass = density_kg_m3 * 4.0 / 3.0 * math.pi * radius**3
    mass = float(intruder["mass"])
    if int(intruder["count"]) != 1 or not math.isclose(mass, expected_mass, rel_tol=1e-9):
        raise LiggghtsError(f"intruder mass {mass} kg != rho*4/3*pi*R^3 = {expected_mass} kg")
    frames = dict(dumps.read_dump_frames(workdir / "snapshots.dump"))
    if counts["snapshot_steps"] not in frames:
        raise LiggghtsError(f"no bed snapshot at step {counts['snapshot_steps']} in the drop's dump")
    (_, final_frame), = dumps.read_dump_frames(workdir / "final.dump")
    for frame in (frames[counts["snapshot_steps"]], final_frame):
        if len(frame) != bed_meta["grain_count"] + 1:
            raise LiggghtsError(f"atoms lost: {len(frame)} atoms in a snapshot, expected {bed_meta['grain_count'] + 1}")
    blocks = int(stop["blocks"])
    x0, y0 = release_point
    record = {
        "density_kg_m3": float(density_kg_m3),
        "stop_reason": stop["reason"],
        "blocks_run": blocks,
        "last_block_mean_speed_m_s": float(stop["mean_speed"]),
        "intruder_mass_kg": mass,
        "intruder_radius_m": radius,
        "intruder_x0_m": x0,
        "intruder_y0_m": y0,
        "steps": blocks * counts["block_steps"],
        "physical_time_s": blocks * counts["block_steps"] * config["simulation"]["timestep_s"],
        "timestep_s": config["simulation"]["timestep_s"],
        "wall_time_s": result.wall_time_s,
        "cpu_time_s": result.cpu_time_s,
    } | extra
    for key, frame in (("snapshot_mid", frames[counts["snapshot_steps"]]), ("snapshot_final", final_frame)):
        with atomic_path(outputs[key]) as out:
            dumps.snapshot_table(frame).to_csv(out, index=False, float_format="%.9g")
    for key, name in (("trajectory", "trajectory.txt"), ("blocks", "blocks.txt")):
        with atomic_path(outputs[key]) as out:
            shutil.copyfile(workdir / name, out)
    write_json(outputs["stop"], record)
    write_drop_record(Path(outputs["stop"]).parent)
    return record


def _resumable_free_fall(folder: Path, release_point: tuple[float, float]) -> dict:
    """The free fall's record, checked: its files as recorded, its release point the drop's."""
    folder = Path(folder)
    for name in FREE_FALL_FILES:
        check_against_record(folder / name)
    meta = read_json(folder / "free_fall.json")
    if (meta["intruder_x0_m"], meta["intruder_y0_m"]) != tuple(release_point):
        raise LiggghtsError(f"{folder}: a free fall from ({meta['intruder_x0_m']}, {meta['intruder_y0_m']}), "
                            f"not from the drop's release point {release_point}")
    return meta


def first_block_mean_speed(rows: np.ndarray, block_steps: int) -> float:
    """The first block's mean intruder speed (m/s) from trajectory rows (raw_rows): the
    samples in.drop's block average takes, every row after t = 0 up to the block's end."""
    first = rows[(rows[:, 0] > 0) & (rows[:, 0] <= block_steps)]
    return float(np.hypot(first[:, 4], first[:, 5]).mean())


def _join_free_fall(folder: Path, workdir: Path, counts: dict) -> None:
    """Make the resumed drop's files whole (in its run folder): the free fall's trajectory rows
    before its own, and the first block's mean speed, sampled on those rows as in.drop's block
    average samples them, before the blocks LIGGGHTS averaged."""
    own = (workdir / "trajectory.txt").read_text().splitlines(keepends=True)
    rows = [line for line in own if not line.startswith("#")]
    text = (folder / "trajectory.txt").read_text() + "".join(rows)
    (workdir / "trajectory.txt").write_text(text)
    mean = first_block_mean_speed(raw_rows(workdir / "trajectory.txt"), counts["block_steps"])
    blocks = (workdir / "blocks.txt").read_text().splitlines(keepends=True)
    header = [line for line in blocks if line.startswith("#")]
    (workdir / "blocks.txt").write_text("".join(header) + f"{counts['block_steps']} {mean:g}\n"
                                        + "".join(line for line in blocks if not line.startswith("#")))
