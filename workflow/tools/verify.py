"""Rerun a few shipped drops at random and check they are bit-identical to their integrity records.

    .venv/bin/python workflow/tools/verify.py [--drops 2] [--seed N] [--configfile config.yaml] [--study NAME]

With --study, the drops are drawn from that study's (the campaign's own among them).

Exit status 1 if any file differs. The seed is printed, so a check can be repeated.
"""
from __future__ import annotations

import argparse
import concurrent.futures
import secrets
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from penetration.operations import verify  # noqa: E402
from penetration.config import ConfigError, load_workflow_config  # noqa: E402
from penetration.runtime import RECORD_NAME, MalformedFileError  # noqa: E402
from penetration.study import drop_config, load_study, plan, study_path  # noqa: E402


def candidates(config: dict, results: Path, study: str | None) -> dict[str, dict]:
    """Drop name -> where it is (folder, the folder its bed was settled in, under results), the
    config it ran with and its density: the campaign's drops, or those of the study."""
    if study is None:
        densities = results / "campaign" / "densities.csv"
        if not densities.exists():
            return {}  # no campaign has run under this results folder
        keys = pd.read_csv(densities, dtype={"density_key": str})["density_key"].tolist()
        return {k: {"folder": f"drops/rho_{k}", "bed": "bed", "config": config, "density": None} for k in keys}
    loaded = load_study(study_path(study), config)
    return {p.drop.key: {"folder": p.folder, "bed": p.settle_folder, "config": drop_config(loaded, p.drop),
                         "density": p.drop.density_kg_m3} for p in plan(loaded, config)}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="rerun shipped drops and compare them byte for byte")
    parser.add_argument("--configfile", default="config.yaml")
    parser.add_argument("--drops", type=int, default=2)
    parser.add_argument("--seed", type=int, default=None)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--study", default=None, help="draw the drops from this study (name or study file)")
    args = parser.parse_args(argv)
    try:
        config = load_workflow_config(args.configfile)
        results = Path(config["results_dir"])
        drops = candidates(config, results, args.study)
    except ConfigError as error:
        print(f"verify: {error}", file=sys.stderr)
        return 2
    shipped = [k for k, drop in drops.items() if (results / drop["folder"] / RECORD_NAME).exists()]
    if not shipped:
        print(f"no recorded drops of {args.study or 'the campaign'} under {results}: nothing to verify", file=sys.stderr)
        return 2
    seed = secrets.randbelow(2**31) if args.seed is None else args.seed
    chosen = verify.pick(shipped, args.drops, seed)
    print(f"verify: {len(chosen)} of {len(shipped)} shipped drops, seed {seed}: {', '.join(chosen)}", flush=True)
    try:
        for key in chosen:
            verify.shipped_record(results / drops[key]["folder"])
    except MalformedFileError as error:
        print(f"verify: {error}", file=sys.stderr)
        return 1
    start = time.time()
    with tempfile.TemporaryDirectory(prefix="verify-") as work:
        def check(key):
            drop = drops[key]
            rerun = verify.rerun_drop(drop["config"], results, key, Path(work), drop["bed"], drop["density"])
            return key, verify.compare_drop(results / drop["folder"], rerun)

        with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
            outcome = list(pool.map(check, chosen))
    failures = 0
    for key, rows in outcome:
        for line in verify.format_rows(key, rows):
            print(line)
        failures += sum(not row["identical"] for row in rows)
    compared = sum(len(rows) for _, rows in outcome)
    print(f"verify: {compared - failures} of {compared} files identical ({time.time() - start:.0f} s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
