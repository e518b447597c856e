"""`snakemake --lint`, failing only on lints that are not known and explained.

    .venv/bin/python workflow/tools/lint.py [--configfile config.yaml] [--study height_density]

The rules of a study's tree (study.smk) exist only with a study chosen: the workflow is linted
with the shipped drop-height study, whose rules include every kind (the impact-scaling ones too).

Snakemake's linter also reports advice that this workflow declines on purpose (no conda
environments: Debian's LIGGGHTS and a pinned venv; see docs/development.md). Each such lint is
listed in ACCEPTED with the reason; any other lint fails, naming the rule or file.
"""
from __future__ import annotations

import argparse
import re
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]

# Lint title (start of it) -> why the workflow keeps it (docs/development.md says more).
ACCEPTED = {
    "Specify a conda environment or container for each rule":
        "LIGGGHTS is Debian's binary (not on conda-forge); the Python rules use the pinned venv",
    "Environment variable PYTHONPATH used but not asserted with envvars directive":
        "common.smk sets PYTHONPATH to the package for the adapters; it reads no user variable",
    "Mixed rules and functions in same snakefile":
        "per-rule helpers (models.smk windows, figures.smk inputs of the generated rules) sit beside their rules",
    "Param build_dir is a prefix of input or output file but hardcoded":
        "latexmk builds the report in results/report/ on the workflow's shared file system",
    "Param templates is a prefix of input or output file but hardcoded":
        "the report's TeX templates are read from the repository's report/ folder (TEXINPUTS)",
    "Param members_path is a prefix of input or output file but hardcoded":
        "the replicate drops are an optional hand-run table: its path is a param, not an input",
    "Param independent_results is a prefix of input or output file but hardcoded":
        "the independent-bed campaign is an optional hand-run study: its folder is named in the log",
}
_HEADER = re.compile(r"^Lints for (rule (\S+)|snakefile (\S+?)):?\s*(\(.*\))?:?$")
_ITEM = re.compile(r"^\s+\* (.+?):?$")


def lints(text: str) -> list[tuple[str, str]]:
    """(where, title) of every lint in the linter's text output."""
    found, where = [], None
    for line in text.splitlines():
        header = _HEADER.match(line)
        if header:
            where = header.group(2) or header.group(3)
            continue
        item = _ITEM.match(line)
        if item and where:
            found.append((where, item.group(1).rstrip(".:")))
    return found


def unexplained(found: list[tuple[str, str]]) -> list[tuple[str, str]]:
    return [(where, title) for where, title in found
            if not any(title.startswith(accepted) for accepted in ACCEPTED)]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configfile", default=str(REPO / "config.yaml"))
    parser.add_argument("--study", default="height_density")
    args = parser.parse_args(argv)
    result = subprocess.run([sys.executable, "-m", "snakemake", "--snakefile", str(REPO / "Snakefile"),
                             "--configfile", args.configfile, "--lint", "--config", f"study={args.study}"],
                            capture_output=True, text=True, cwd=REPO)
    found = lints(result.stdout + result.stderr)
    if not found and result.returncode != 0:
        print(result.stderr[-3000:], file=sys.stderr)
        print("lint: snakemake --lint failed without reporting lints", file=sys.stderr)
        return 1
    bad = unexplained(found)
    for where, title in bad:
        print(f"lint: {where}: {title}", file=sys.stderr)
    print(f"lint: {len(found)} lints, {len(found) - len(bad)} known and explained, {len(bad)} new")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
