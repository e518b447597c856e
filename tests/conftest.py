"""Fixtures shared by test modules."""
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from penetration.config import load_config

REPO = Path(__file__).resolve().parents[1]
REDUCED = REPO / "config" / "reduced.yaml"


@pytest.fixture(scope="session")
def reduced_run(tmp_path_factory):
    """The whole reduced-bed workflow run locally once (settle, 8 drops, ..., report).

    Session-wide because test_workflow.py checks it and test_scale_out.py compares the Slurm
    and MPI runs with it; a second local run would add minutes to CI.
    """
    if shutil.which("liggghts") is None:
        pytest.fail("liggghts is not installed: run `make setup`")
    workdir = tmp_path_factory.mktemp("reduced")
    command = [sys.executable, "-m", "snakemake", "--snakefile", str(REPO / "Snakefile"),
               "--directory", str(workdir), "--configfile", str(REDUCED), "-j2"]
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        raise AssertionError(f"reduced run failed:\n{result.stdout[-3000:]}\n{result.stderr[-5000:]}")
    return workdir, load_config(REDUCED)
