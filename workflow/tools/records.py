"""Write the integrity records of finished drops and beds that have none, from their files.

    .venv/bin/python workflow/tools/records.py [--configfile config.yaml]     (or `make records`)

For results written before the jobs wrote records (penetration/operations/backfill.py): each
unrecorded folder is checked as its consumers would check it, then recorded. Exit status 1 if
a folder was refused or differs from its record.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from penetration.config import ConfigError, load_workflow_config  # noqa: E402
from penetration.operations.backfill import record_finished_jobs  # noqa: E402


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configfile", default="config.yaml")
    args = parser.parse_args(argv)
    try:
        config = load_workflow_config(args.configfile)
    except ConfigError as error:
        print(f"records: {error}", file=sys.stderr)
        return 2
    report = record_finished_jobs(config["results_dir"], config["simulation"]["output_interval_s"],
                                  config["bed"]["grain_count"])
    print("\n".join(report.lines()))
    return 1 if report.refused or report.differing else 0


if __name__ == "__main__":
    sys.exit(main())
