"""One-screen summary of a campaign, read only from what is on disk.

Works while `make` runs in another terminal and after an interrupted run:
`python -m penetration.operations.status [--configfile config.yaml] [--jobs 2] [--study NAME]`
(or `make status`, `make status NAME=<study>`): with a study, its drops (the campaign's own
and those of the shared store, by their study keys), its beds and its tree. A drop is
- done:        its integrity record (written last) exists and every output matches it;
- damaged:     an output differs from the record, is missing, or the record is damaged: `make`
               reruns that drop alone (common.smk forces it; rule all asks for every output);
- unrecorded:  every output but no integrity record (written before records existed):
               `make records` records the files if they agree with each other;
- running:     its LIGGGHTS log changed within the last `stale_s` seconds;
- interrupted: its runner log records a signal (SIGTERM, SIGINT, SIGHUP) that stopped it;
- failed:      its runner log records a failure, or its log went quiet without a stop record;
- to do:       nothing of it on disk yet.
"""
from __future__ import annotations

import argparse
import statistics
import time
from dataclasses import dataclass, field
from pathlib import Path

from penetration.config import ConfigError, load_workflow_config
from penetration.release import VERSION
from penetration.runtime import MalformedFileError, read_json, record_path
from penetration.simulation.beds import bed_count, bed_dir
from penetration.simulation.campaign import campaign_table
from penetration.simulation.records import DROP_FILES, bed_damage, record_state
from penetration.study import STUDY_TREE, load_study, plan, study_path


# What `make status` says of a drop whose integrity record names no version.
UNVERSIONED = "before 1.0.0"


@dataclass
class CampaignStatus:
    total: int
    done: list[str] = field(default_factory=list)
    running: list[str] = field(default_factory=list)
    failed: list[str] = field(default_factory=list)
    interrupted: list[str] = field(default_factory=list)
    todo: list[str] = field(default_factory=list)
    damaged: dict[str, str] = field(default_factory=dict)  # density key -> what is wrong
    unrecorded: list[str] = field(default_factory=list)
    capped: list[str] = field(default_factory=list)
    wall_times_s: list[float] = field(default_factory=list)
    stages: dict[str, str] = field(default_factory=dict)
    settle: str = "to do"
    made_by: dict[str, int] = field(default_factory=dict)  # workflow version -> finished drops

    def add_version(self, folder: Path) -> None:
        """Count the workflow version that wrote the drop's integrity record."""
        version = read_json(record_path(folder)).get("workflow_version", UNVERSIONED)
        self.made_by[version] = self.made_by.get(version, 0) + 1

    def eta_s(self, jobs: int) -> float | None:
        if not self.wall_times_s:
            return None
        remaining = (len(self.todo) + len(self.failed) + len(self.interrupted) + len(self.damaged)
                     + 0.5 * len(self.running))
        return remaining * statistics.mean(self.wall_times_s) / max(jobs, 1)


def settle_state(results: Path, folder: str, now: float, stale_s: float) -> str:
    """'done', 'damaged (...)', 'interrupted', 'running', 'failed or interrupted' or 'to do' for the
    bed in results/<folder>."""
    log = results / "logs" / folder / "settle.log"
    runner = results / "logs" / folder / "settle.runner.log"
    if (results / folder / "bed.json").exists() or record_path(results / folder) is not None:
        damage = bed_damage(results / folder)
        return f"damaged ({damage})" if damage else "done"
    if "interrupted" in _runner_errors(runner):
        return "interrupted"
    if log.exists():
        return "running" if now - log.stat().st_mtime < stale_s else "failed or interrupted"
    return "to do"


def _runner_errors(runner: Path) -> set[str]:
    """What the runner log records: 'interrupted' (a signal, liggghts.Interrupted), 'error'."""
    text = runner.read_text(errors="replace") if runner.exists() else ""
    return ({"interrupted"} if " ERROR interrupted by SIG" in text else set()) | ({"error"} if " ERROR " in text else set())


def finished_drop(folder: Path) -> tuple[dict | None, str | None]:
    """A finished drop's stop record, or what is wrong with its outputs: 'unrecorded', or how
    they differ from the integrity record (a changed or missing file, a damaged record)."""
    state, differences = record_state(folder, DROP_FILES)
    if state == "unrecorded":
        return None, "unrecorded"
    if state != "matches":
        missing = [name for name in DROP_FILES if not (folder / name).exists()]
        return None, "; ".join(differences) or (", ".join(missing) + " missing")
    try:
        record = read_json(folder / "stop.json")
    except MalformedFileError as error:
        return None, str(error)
    lacking = [key for key in ("stop_reason", "wall_time_s") if key not in record]
    return (None, f"stop.json lacks {', '.join(lacking)}") if lacking else (record, None)


def drop_state(results: Path, key: str, now: float, stale_s: float, folder: str | None = None) -> str:
    """'done', 'damaged', 'interrupted', 'failed', 'running' or 'todo' (module docstring) of the
    campaign drop of density key `key`, or of the drop in results/<folder> (a study's)."""
    folder = folder or f"drops/rho_{key}"
    log = results / "logs" / f"{folder}.log"
    if (results / folder / "stop.json").exists() or record_path(results / folder) is not None:
        return "done"  # or damaged: collect reads the outputs
    errors = _runner_errors(results / "logs" / f"{folder}.runner.log")
    if "interrupted" in errors:
        return "interrupted"
    if errors:
        return "failed"
    if log.exists():
        return "running" if now - log.stat().st_mtime < stale_s else "failed"
    return "todo"


def _newest_mtime(paths) -> float:
    return max((p.stat().st_mtime for p in paths if p.exists()), default=0.0)


def collect(config: dict, stale_s: float = 120.0, now: float | None = None, study: str | None = None) -> CampaignStatus:
    """The campaign's status, or with `study` (a name or a study file) that study's."""
    results = Path(config["results_dir"])
    now = time.time() if now is None else now
    if study is None:
        keys = list(campaign_table(config["campaign"])["density_key"])
        n_beds = bed_count(config["campaign"]["beds"], len(keys))
        folders = {key: f"drops/rho_{key}" for key in keys}
        beds = [bed_dir(k, n_beds) for k in range(n_beds)]
        tree = results
        # With independent beds the campaign ends at its models (Snakefile, rule all).
        stages = [("dataset", "dataset/drops.csv"), ("models", "models/sweep.csv"),
                  *([("report", "report/report.pdf")] if n_beds == 1 else [])]
    else:
        loaded = load_study(study_path(study), config)
        planned = plan(loaded, config)
        keys = [p.drop.key for p in planned]
        folders = {p.drop.key: p.folder for p in planned}
        beds = sorted({p.bed_folder for p in planned})
        tree = results / STUDY_TREE / loaded.name
        stages = [("dataset", "dataset/drops.csv"), ("comparison", "comparison/scores.csv"),
                  ("report", "report/report.pdf")]
    status = CampaignStatus(total=len(keys))
    bed_states = [settle_state(results, folder, now, stale_s) for folder in beds]
    if len(beds) == 1:
        status.settle = bed_states[0]
    else:
        counts = {state: bed_states.count(state) for state in dict.fromkeys(bed_states)}
        status.settle = f"{len(beds)} beds: " + ", ".join(f"{n} {state}" for state, n in counts.items())
    for key in keys:
        state = drop_state(results, key, now, stale_s, folders[key])
        if state != "done":
            getattr(status, state).append(key)
            continue
        record, damage = finished_drop(results / folders[key])
        if damage == "unrecorded":
            status.unrecorded.append(key)
            continue
        if damage:
            status.damaged[key] = damage
            continue
        status.done.append(key)
        status.add_version(results / folders[key])
        status.wall_times_s.append(record["wall_time_s"])
        if record["stop_reason"] == "capped":
            status.capped.append(key)
    upstream = _newest_mtime([results / folders[k] / "stop.json" for k in keys])
    for stage, relative in stages:
        artifact = tree / relative
        if not artifact.exists():
            status.stages[stage] = "missing"
        elif len(status.done) < len(keys) or artifact.stat().st_mtime < upstream:
            status.stages[stage] = "out of date"
        else:
            status.stages[stage] = "up to date"
        upstream = max(upstream, artifact.stat().st_mtime if artifact.exists() else 0.0)
    return status


def render(status: CampaignStatus, jobs: int) -> str:
    lines = [
        f"workflow version {VERSION}",
        f"settle: {status.settle}",
        f"drops: {len(status.done)} done, {len(status.running)} running, {len(status.failed)} failed, "
        + (f"{len(status.interrupted)} interrupted, " if status.interrupted else "")
        + (f"{len(status.damaged)} damaged, " if status.damaged else "")
        + (f"{len(status.unrecorded)} unrecorded, " if status.unrecorded else "")
        + f"{len(status.todo)} to do (of {status.total}); {len(status.capped)} capped",
    ]
    if status.made_by:
        lines.append("finished drops by the workflow version that made them: "
                     + ", ".join(f"{version} {n}" for version, n in sorted(status.made_by.items())))
    if status.wall_times_s:
        eta = status.eta_s(jobs)
        lines.append(f"mean wall time per drop: {statistics.mean(status.wall_times_s):.0f} s; "
                     f"estimated time to completion with {jobs} jobs: {eta / 60:.0f} min")
    if status.running:
        lines.append("running: " + ", ".join(status.running))
    if status.failed:
        lines.append("failed: " + ", ".join(status.failed) + "  (see the drop's log under results/logs/)")
    if status.interrupted:
        lines.append("interrupted: " + ", ".join(status.interrupted) + "  (`make` runs them again)")
    for key, what in status.damaged.items():
        lines.append(f"damaged: {key} ({what}); `make` reruns this drop alone")
    if status.unrecorded:
        lines.append("unrecorded (no integrity record): " + ", ".join(status.unrecorded)
                     + "  (`make records` records their files if they agree with each other)")
    if status.capped:
        lines.append("capped: " + ", ".join(status.capped))
    lines.append("downstream: " + ", ".join(f"{k} {v}" for k, v in status.stages.items()))
    return "\n".join(lines)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configfile", default="config.yaml")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--study", default=None, help="a study's name (studies/<name>.yaml) or study file")
    parser.add_argument("--stale-seconds", type=float, default=120.0,
                        help="a log silent for longer than this counts as a dead run")
    args = parser.parse_args(argv)
    try:
        config = load_workflow_config(args.configfile)
        status = collect(config, args.stale_seconds, study=args.study)
    except ConfigError as error:
        raise SystemExit(f"status: {error}") from None
    print(render(status, args.jobs))


if __name__ == "__main__":
    main()
