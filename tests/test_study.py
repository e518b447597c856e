"""Study files (penetration/study.py): schema and keys checked by name, levels, designs,
replicates, and drop keys that are readable and stay the same when a study grows."""
from __future__ import annotations

import math

import pytest
import yaml

from penetration.config import ConfigError
from penetration.study import StudyDrop, factor_levels, level_text, load_study, study_drops, study_path

pytestmark = pytest.mark.unit

DENSITY = {"key": "density_kg_m3", "label": "rho", "values": [20.0]}


def study_file(tmp_path, name="toy", **spec):
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump({"description": "a toy study", **spec}))
    return path


def keys(path):
    return [drop.key for drop in study_drops(load_study(path))]


def test_the_shipped_height_study_is_four_gaps_by_ten_densities():
    study = load_study(study_path("height_density"))
    drops = study_drops(study)
    assert len(drops) == 40
    assert drops[0] == StudyDrop(key="gap_0.001__rho_10.000", levels={"gap": 0.001, "rho": 10.0},
                                 density_kg_m3=10.0, overrides={"drop": {"gap_m": 0.001}})
    assert sorted({d.levels["gap"] for d in drops}) == [0.001, 0.01, 0.04, 0.1]
    assert [d.density_kg_m3 for d in drops[:10]] == [10.0, 13.889, 17.778, 21.667, 25.556, 29.444, 33.333,
                                                     37.222, 41.111, 45.0]


def test_levels_linear_log_and_seeded_random_read_as_their_keys():
    assert factor_levels({"linear": {"start": 0.1, "stop": 0.5, "count": 5}}) == [0.1, 0.2, 0.3, 0.4, 0.5]
    assert factor_levels({"log": {"start": 0.001, "stop": 0.1, "count": 3}}) == [0.001, 0.01, 0.1]
    drawn = factor_levels({"random": {"low": 0.2, "high": 0.6, "count": 4, "seed": 7}})
    assert drawn == factor_levels({"random": {"low": 0.2, "high": 0.6, "count": 4, "seed": 7}})
    assert all(0.2 <= v < 0.6 for v in drawn) and len(set(drawn)) == 4
    assert [level_text(v) for v in (0.3, 45.0, 1e-6, -1.0)] == ["0.3", "45", "1e-06", "-1"]


def test_a_grown_study_keeps_the_keys_of_its_first_drops(tmp_path):
    small = study_file(tmp_path, "small", factors=[{"key": "material.friction", "label": "mu", "values": [0.3, 0.5]},
                                                   DENSITY])
    grown = study_file(tmp_path, "grown", factors=[{"key": "material.friction", "label": "mu",
                                                    "values": [0.3, 0.5, 0.7]}, DENSITY])
    assert keys(small) == ["mu_0.3__rho_20.000", "mu_0.5__rho_20.000"]
    assert keys(grown)[:2] == keys(small) and keys(grown)[2] == "mu_0.7__rho_20.000"


def test_replicates_shift_the_release_point_and_name_the_shift(tmp_path):
    path = study_file(tmp_path, factors=[DENSITY], replicates={"release_x_offsets_um": [-1, 0, 1]})
    drops = study_drops(load_study(path))
    assert [d.key for d in drops] == ["rho_20.000__dx_-1um", "rho_20.000__dx_0um", "rho_20.000__dx_1um"]
    box_x = load_study(path).config["bed"]["box_x_m"]
    assert [d.overrides["drop"]["intruder_x0_m"] for d in drops] == [box_x / 2 - 1e-6, box_x / 2, box_x / 2 + 1e-6]
    assert math.isclose(drops[2].release_x_offset_m, 1e-6)


def test_a_table_design_drops_only_its_rows(tmp_path):
    path = study_file(tmp_path, factors=[{"key": "drop.gap_m", "label": "gap", "values": [0.001, 0.01]},
                                         {"key": "density_kg_m3", "label": "rho", "values": [10, 40]}],
                      design={"kind": "table", "rows": [{"gap": 0.001, "rho": 10}, {"gap": 0.01, "rho": 40}]})
    assert keys(path) == ["gap_0.001__rho_10.000", "gap_0.01__rho_40.000"]


@pytest.mark.parametrize("spec, says", [
    ({"factors": [{"key": "material.frictoin", "label": "mu", "values": [0.3]}, DENSITY]},
     "key 'factors.0.key': 'material.frictoin' is neither density_kg_m3 nor a key of the config schema"),
    ({"factors": [{"key": "material.friction", "label": "mu", "values": [0.3], "linear": {"start": 0, "stop": 1, "count": 2}},
                  DENSITY]}, "key 'factors.0': "),
    ({"factors": [{"key": "models.cv_folds", "label": "folds", "values": [3]}, DENSITY]},
     "key 'factors.0.key': 'models.cv_folds' does not change a drop; a factor is a key of bed, material, simulation, drop"),
    ({"factors": [DENSITY], "replicate": {}}, "key '(top level)': Additional properties are not allowed ('replicate'"),
    ({"factors": [{"key": "material.friction", "label": "mu", "values": [-0.3]}, DENSITY]},
     "drop mu_-0.3__rho_20.000: invalid configuration:\n  config key 'material.friction'"),
    ({"factors": [{"key": "drop.gap_m", "label": "gap", "log": {"start": 0, "stop": 0.1, "count": 3}}, DENSITY]},
     "key 'factors.0.log': a log range needs start and stop > 0"),
    ({"factors": [{"key": "drop.gap_m", "label": "rho", "values": [0.01]}, DENSITY]}, "key 'factors': labels ['rho', 'rho'] repeat"),
    ({"factors": [{"key": "drop.gap_m", "label": "gap", "values": [0.01, 0.010000000000001]}, DENSITY]},
     "factor 'gap' repeats a level"),
    ({"factors": [{"key": "drop.gap_m", "label": "gap", "values": [0.01]}]},
     "a study needs the factor density_kg_m3"),
    ({"factors": [DENSITY], "design": {"kind": "table", "rows": [{"mu": 1}]}},
     "key 'design.rows.0': labels ['mu'], expected ['rho']"),
    ({"factors": [DENSITY], "base": {"material": {"friction": float("nan")}}},
     "base: config key 'material.friction' is not a finite number"),
])
def test_a_bad_study_file_is_refused_naming_the_file_and_the_key(tmp_path, spec, says):
    path = study_file(tmp_path, **spec)
    with pytest.raises(ConfigError) as raised:
        study_drops(load_study(path))
    assert says in str(raised.value) and str(raised.value).startswith(f"study file {path}: ")


def test_an_unknown_study_name_lists_the_known_ones():
    with pytest.raises(ConfigError, match=r"no study 'nope' \(studies/nope.yaml\); known: .*height_density"):
        study_path("nope")
