"""The two ways a drop runs faster, together, on the reduced bed of conftest.reduced_run: the
Hooke table (liggghts.hooke_constants: per_type_pair) and the shared free fall
(drop.shared_free_fall). The fast drop must be the drop the workflow ran (the stage-0 deck,
per-contact constants) up to the first contact, bit for bit, and a whole drop after it: one
trajectory from t = 0, the first block's mean speed as LIGGGHTS averages it, a depth the chaos
of a drop can explain. (The table's constants against LIGGGHTS's own: test_contact_collision.py.)"""
import json

import numpy as np
import pytest

from penetration.config import load_config
from penetration.simulation import liggghts
from penetration.simulation.steps import step_counts

pytestmark = [pytest.mark.integration, pytest.mark.e2e]

from conftest import REDUCED  # noqa: E402


def rows_of(path):
    return liggghts.raw_rows(path)


@pytest.fixture(scope="module")
def shipped(reduced_run):
    """The reduced run's bed and its lightest drop (stage 0, per-contact constants)."""
    workdir, config = reduced_run
    local = workdir / config["results_dir"]
    folder = sorted((local / "drops").glob("rho_*"))[0]
    return {"bed": local / "bed", "drop": folder, "density": float(folder.name.removeprefix("rho_")),
            "meta": json.loads((local / "bed" / "bed.json").read_text())}


def run_drop(shipped, folder, free_fall=None, **overrides):
    config = load_config(REDUCED, overrides=overrides)
    bed = shipped["bed"]
    return liggghts.drop(config, shipped["density"], bed / "bed.restart", bed / "grains.csv", shipped["meta"],
                         liggghts.drop_outputs(folder), folder / "drop.log", free_fall_folder=free_fall)


def test_a_fast_drop_is_the_drop_until_its_first_contact_and_a_whole_drop_after_it(shipped, tmp_path):
    overrides = {"drop": {"shared_free_fall": True}, "liggghts": {"hooke_constants": "per_type_pair"}}
    config = load_config(REDUCED, overrides=overrides)
    fall = tmp_path / "free_fall"
    meta = liggghts.free_fall(config, shipped["bed"] / "bed.restart", shipped["bed"] / "grains.csv", shipped["meta"],
                              fall, fall / "free_fall.log")
    assert 0 < meta["physical_time_s"] <= meta["first_contact_time_s"] - liggghts.FREE_FALL_MARGIN_S
    record = run_drop(shipped, tmp_path / "drop", free_fall=fall, **overrides)
    assert "pair_style      gran model hooke/stiffness" in (tmp_path / "drop" / "drop.log").read_text()
    assert record["intruder_mass_kg"] == json.loads((shipped["drop"] / "stop.json").read_text())["intruder_mass_kg"]
    assert record["shared_free_fall_steps"] == meta["steps"]
    resumed, plain = rows_of(tmp_path / "drop" / "trajectory.txt"), rows_of(shipped["drop"] / "trajectory.txt")
    counts = step_counts(config)
    # One trajectory from t = 0, a row every output interval, to the end the record gives.
    assert (np.diff(resumed[:, 0]) == counts["output_steps"]).all() and resumed[0, 0] == 0
    assert resumed[-1, 1] == pytest.approx(record["physical_time_s"], rel=1e-12)
    assert (tmp_path / "drop" / "trajectory.txt").read_text().count("step time") == 1
    # The shared rows are the drop's own, bit for bit, up to the restart, and so are the rows of
    # the fall after it (the intruder meets nothing: neither the table nor the restart can show).
    falling = resumed[:, 1] < meta["first_contact_time_s"]
    assert falling.sum() > meta["steps"] // counts["output_steps"] + 1
    np.testing.assert_array_equal(resumed[falling], plain[:len(resumed)][falling])
    # The first block's mean as the runner computes it is the mean LIGGGHTS's average gives.
    liggghts_first = float((shipped["drop"] / "blocks.txt").read_text().splitlines()[2].split()[1])
    assert f"{liggghts.first_block_mean_speed(plain, counts['block_steps']):g}" == f"{liggghts_first:g}"
    blocks = (tmp_path / "drop" / "blocks.txt").read_text().splitlines()
    assert blocks[2].split()[0] == str(counts["block_steps"]) and len(blocks) == 2 + record["blocks_run"]
    depth = [rows[0, 3] - rows[:, 3].min() for rows in (resumed, plain)]
    assert abs(depth[0] - depth[1]) < 2e-3, depth
    # A drop that does not share the fall refuses a free fall folder, and the reverse.
    with pytest.raises(ValueError, match="shared_free_fall"):
        run_drop(shipped, tmp_path / "refused", free_fall=fall)
