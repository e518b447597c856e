"""The force network of a visual dump (analysis/force_network.py), on frames built by hand whose
statistics are worked out here, and the dump reader it uses (simulation/dumps.py read_frames)."""
import math

import numpy as np
import pandas as pd
import pytest

from penetration.analysis import force_chains
from penetration.analysis import force_network as fn
from penetration.runtime import MalformedFileError
from penetration.simulation import dumps

pytestmark = pytest.mark.unit

R = 0.001          # grain radius (m)
RI = 0.004         # intruder radius (m)


def dump_text(kind: str, step: int, columns: str, rows: list[list[float]]) -> str:
    header = "ATOMS" if kind == "atoms" else "ENTRIES"
    body = "".join(" ".join(f"{v:.12g}" for v in row) + "\n" for row in rows)
    return (f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF {header}\n{len(rows)}\nITEM: BOX BOUNDS ff ff ff\n"
            f"0 0.1\n0 0.2\n-0.005 0.005\nITEM: {header} {columns}\n{body}")


# A column of three grains under the intruder (ids 1-3, bottom to top), a fourth grain (id 4) off
# to the side, and the intruder (id 5) on top of grain 3.
GRAINS = [[1, 1, 0.05, 0.001, 0, 0, R], [2, 1, 0.05, 0.003, 0, 0, R], [3, 1, 0.05, 0.005, 0, -0.1, R],
          [4, 1, 0.02, 0.001, 0.3, 0.4, R], [5, 2, 0.05, 0.010, 0, -0.5, RI]]
GRAIN_COLUMNS = "id type x y vx vy radius"
CONTACT_COLUMNS = " ".join(f"c_visual_contacts[{i}]" for i in range(1, 8))


def contacts(forces: dict[tuple[int, int], float]) -> list[list[float]]:
    """Contact rows (id1 id2 periodic fx fy fz delta) with vertical forces of the given sizes."""
    return [[a, b, 0, 0.0, f, 0.0, 1e-7] for (a, b), f in forces.items()]


REST = {(1, 2): 2e-6, (2, 3): 1e-6, (1, 4): 1e-6}
# After the impact: the column carries the intruder's push, the side contact is unchanged, and
# the intruder touches grain 3.
IMPACT = {(1, 2): 10e-6, (2, 3): 9e-6, (3, 5): 8e-6, (1, 4): 1e-6}


@pytest.fixture
def folder(tmp_path):
    (tmp_path / "grains.dump").write_text(dump_text("atoms", 0, GRAIN_COLUMNS, GRAINS)
                                          + dump_text("atoms", 1000, GRAIN_COLUMNS, GRAINS))
    (tmp_path / "contacts.dump").write_text(dump_text("local", 0, CONTACT_COLUMNS, contacts(REST))
                                            + dump_text("local", 1000, CONTACT_COLUMNS, contacts(IMPACT)))
    return tmp_path


def test_frames_are_read_with_contacts_pointing_at_their_atoms(folder):
    rest, impact = fn.read_visual(folder, timestep_s=1e-6)
    assert (rest.step, impact.step) == (0, 1000)
    assert impact.time_s == pytest.approx(1e-3)
    assert impact.grains.iloc[impact.intruder]["id"] == 5
    ids = impact.grains["id"].to_numpy()
    assert list(zip(ids[impact.first], ids[impact.second])) == list(IMPACT)
    assert impact.force_magnitude_N == pytest.approx(list(IMPACT.values()))


def test_the_statistics_are_those_worked_out_by_hand(folder):
    frames = fn.read_visual(folder, timestep_s=1e-6)
    table = fn.statistics(frames, excess_factor=1.0)
    rest, impact = table.iloc[0], table.iloc[1]
    # Contacts per grain (the intruder not averaged): at rest 1:2, 2:2, 3:1, 4:1 of 4 grains; after
    # the impact grain 3 also touches the intruder.
    assert rest["coordination_number"] == pytest.approx(6 / 4)
    assert impact["coordination_number"] == pytest.approx(7 / 4)
    # The strongest 10 % of 4 contacts is one contact: 10 of 28 uN.
    assert impact["top_decile_force_fraction"] == pytest.approx(10 / 28)
    assert impact["max_force_N"] == pytest.approx(10e-6)
    assert impact["intruder_force_N"] == pytest.approx(8e-6)
    # Mean force at rest 4/3 uN. Excess over rest: (1,2) 8, (2,3) 8, (3,5) 8, (1,4) 0 uN.
    assert impact["loaded_contacts"] == 3 and impact["chain_contacts"] == 3
    # Deepest chain contact: between grains 1 and 2 at y = 2 mm; intruder bottom at 6 mm.
    assert impact["chain_depth_m"] == pytest.approx(0.006 - 0.002)
    assert rest["loaded_contacts"] == 0 and math.isnan(rest["chain_depth_m"])


def test_a_loaded_contact_not_connected_to_the_intruder_is_not_in_the_chain(folder):
    frames = fn.read_visual(folder, timestep_s=1e-6)
    impact = frames[1]
    cut = dict(IMPACT)
    cut[(2, 3)] = 1.5e-6          # excess 0.5 uN < 4/3 uN: the column is cut above grain 2
    rows = np.array(contacts(cut))
    cut_frame = fn.Frame(impact.step, impact.time_s, impact.grains, impact.first, impact.second,
                         rows[:, 3:5], rows[:, 6])
    rest = fn.RestState.of(frames[0])
    loaded = fn.loaded(cut_frame, rest, 1.0)
    assert loaded.tolist() == [True, False, True, False]
    in_chain = fn.chain(cut_frame, loaded)
    assert in_chain.tolist() == [False, False, True, False]
    # Only the contact of grain 3 with the intruder is left: at y = 5 mm + 1 mm * 1/5.
    assert fn.chain_depth_m(cut_frame, in_chain) == pytest.approx(0.006 - (0.005 + 0.005 * 1 / 5))


def test_grain_forces_sum_the_forces_on_each_atom(folder):
    impact = fn.read_visual(folder, timestep_s=1e-6)[1]
    by_id = dict(zip(impact.grains["id"], fn.grain_force_N(impact)))
    assert by_id == pytest.approx({1: 11e-6, 2: 19e-6, 3: 17e-6, 4: 1e-6, 5: 8e-6})


def test_instants_time_span_and_spread_keys():
    assert fn.instant_times_s(0.0277, 0.05, 0.24, 0.005) == pytest.approx(
        {"early": 0.0327, "window_end": 0.05, "deepest": 0.24})
    keys = [f"{d:.3f}" for d in (30, 10, 20, 45, 15)]
    assert force_chains.spread_keys(keys, [30, 10, 20, 45, 15], 3) == ["10.000", "20.000", "45.000"]
    assert force_chains.spread_keys(keys, [30, 10, 20, 45, 15], 9) == ["10.000", "15.000", "20.000", "30.000", "45.000"]


def test_in_span_keeps_the_frames_inside_and_refuses_an_empty_span(folder):
    frames = fn.read_visual(folder, timestep_s=1e-6)
    assert [f.step for f in fn.in_span(frames, (None, None))] == [0, 1000]
    assert [f.step for f in fn.in_span(frames, (0.0005, None))] == [1000]
    with pytest.raises(ValueError, match="visual.time_span_s"):
        fn.in_span(frames, (0.002, 0.003))


def test_the_network_drops_table_reads_each_drop_at_the_end_of_the_window():
    statistics = pd.DataFrame({"time_s": [0.0, 0.049, 0.0502, 0.06], "intruder_y_m": [0.1, 0.09, 0.08, 0.07],
                               "chain_depth_m": [np.nan, 0.03, 0.0755, 0.01],
                               "coordination_number": [3.4, 2.9, 2.7, 2.8],
                               "top_decile_force_fraction": [0.35, 0.3, 0.28, 0.3]})
    drops = pd.DataFrame({"density_key": ["12.000"], "density_kg_m3": [12.0], "penetration_depth_m": [0.02]})
    features = pd.DataFrame({"density_key": ["12.000", "12.000"], "window_s": [0.02, 0.05], "y_m": [0.11, 0.105]})
    table = force_chains.network_drops(["12.000"], [statistics], drops, features, window_s=0.05,
                                       intruder_radius_m=0.001)
    row = table.iloc[0]
    assert row["y_at_window_end_m"] == 0.105                  # from the 50 ms window, not the 20 ms one
    assert row["chain_depth_at_window_end_m"] == 0.0755       # the frame at 50.2 ms, the nearest
    assert row["chain_bottom_height_at_window_end_m"] == pytest.approx(0.08 - 0.001 - 0.0755)
    assert row["coordination_at_window_end"] == 2.7 and row["max_chain_depth_m"] == 0.0755
    assert row["chain_bottom_height_at_window_end_m"] < force_chains.FLOOR_REACH_M


def test_the_summary_correlations_are_pearson_r():
    drops = pd.DataFrame({"density_key": ["10.000", "20.000", "30.000", "40.000"],
                          "penetration_depth_m": [1.0, 2.0, 3.0, 4.0],
                          "chain_depth_at_window_end_m": [2.0, 4.0, 6.0, 8.0],
                          "chain_bottom_height_at_window_end_m": [0.001, 0.01, 0.003, 0.02],
                          "y_at_window_end_m": [4.0, 3.0, 2.5, 1.0]})
    result = force_chains.summary(drops, window_s=0.05, early_offset_s=0.005)
    assert result["keys"] == ["10.000", "20.000", "30.000", "40.000"] and result["window_s"] == 0.05
    assert result["chain_depth"]["pearson_r"] == pytest.approx(1.0)
    r = np.corrcoef(drops["y_at_window_end_m"], drops["penetration_depth_m"])[0, 1]
    assert result["y_at_window_end"] == pytest.approx({"pearson_r": r, "r_squared": r * r})
    assert result["chain_reaches_floor"] == 2                  # under 4 mm above the floor


def test_a_truncated_dump_is_refused_naming_the_file(tmp_path):
    text = dump_text("local", 0, CONTACT_COLUMNS, contacts(IMPACT))
    path = tmp_path / "contacts.dump"
    path.write_text(text[: len(text) - 30])
    with pytest.raises(MalformedFileError, match="contacts.dump"):
        dumps.read_frames(path)


def test_frames_at_different_steps_are_refused(folder):
    (folder / "contacts.dump").write_text(dump_text("local", 0, CONTACT_COLUMNS, contacts(REST)))
    with pytest.raises(MalformedFileError, match="different steps"):
        fn.read_visual(folder, timestep_s=1e-6)
