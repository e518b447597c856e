"""Link the drops and beds another campaign already ran into the shared store, for a study.

    .venv/bin/python workflow/tools/adopt_study.py --study independent_beds --source config/independent_beds.yaml

Each study drop that is a drop of the source campaign (same bed, same settings;
penetration/operations/adoption.py) is linked with its integrity record, so that `make study`
reads it rather than running it again. Exit status 1 if a source drop was refused.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from penetration.config import ConfigError, load_workflow_config  # noqa: E402
from penetration.operations.adoption import adopt  # noqa: E402
from penetration.study import load_study, plan, study_path  # noqa: E402


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configfile", default="config.yaml")
    parser.add_argument("--study", required=True)
    parser.add_argument("--source", required=True, help="the config (overlay) of the campaign that ran the drops")
    args = parser.parse_args(argv)
    try:
        config = load_workflow_config(args.configfile)
        source = load_workflow_config(args.source)
        study = load_study(study_path(args.study), config)
    except ConfigError as error:
        print(f"adopt: {error}", file=sys.stderr)
        return 2
    report = adopt(plan(study, config), config["results_dir"], source)
    print("\n".join(report.lines()))
    return 1 if report.refused else 0


if __name__ == "__main__":
    sys.exit(main())
