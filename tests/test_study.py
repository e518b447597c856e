"""Study files (penetration/study.py): schema and keys checked by name, levels, designs,
replicates, and drop keys that are readable and stay the same when a study grows."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from penetration.config import ConfigError, workflow_config
from penetration.simulation import identity
from penetration.learning import study_comparison
from penetration.publish.study_report import display_level
from penetration.study import (STORE_BEDS, STORE_DROPS, StudyDrop, base_levels, factor_levels, level_text, load_study,
                               plan, study_drops, study_path, study_twins)

REPO = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.unit

DENSITY = {"key": "density_kg_m3", "label": "rho", "values": [20.0]}


def study_file(tmp_path, name="toy", **spec):
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump({"description": "a toy study", **spec}))
    return path


def keys(path):
    return [drop.key for drop in study_drops(load_study(path))]


def test_the_shipped_height_study_is_four_gaps_by_ten_campaign_densities():
    study = load_study(study_path("height_density"))
    drops = study_drops(study)
    assert len(drops) == 40
    assert drops[0] == StudyDrop(key="gap_0.001__rho_10.132", levels={"gap": 0.001, "rho": 10.132},
                                 density_kg_m3=10.132, overrides={"drop": {"gap_m": 0.001}})
    assert sorted({d.levels["gap"] for d in drops}) == [0.001, 0.01, 0.04, 0.1]
    # The campaign's own densities nearest ten even steps over [10, 45] kg/m^3.
    campaign = pd.read_csv(REPO / "results" / "campaign" / "densities.csv")["density_kg_m3"].to_numpy()
    nearest = [float(campaign[np.argmin(abs(campaign - target))]) for target in np.linspace(10, 45, 10)]
    assert [d.density_kg_m3 for d in drops[:10]] == nearest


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
    assert [d.overrides.get("drop", {}).get("intruder_x0_m") for d in drops] == [box_x / 2 - 1e-6, None, box_x / 2 + 1e-6]
    assert math.isclose(drops[2].release_x_offset_m, 1e-6)


def test_the_unshifted_replicate_is_the_drop_without_replicates(tmp_path):
    replicated = study_file(tmp_path, "replicated", factors=[DENSITY], replicates={"release_x_offsets_um": [0, 1]})
    single = study_file(tmp_path, "single", factors=[DENSITY])
    (unshifted, _), (alone,) = plan(load_study(replicated), CAMPAIGN), plan(load_study(single), CAMPAIGN)
    assert unshifted.drop.key == "rho_20.000__dx_0um" and alone.drop.key == "rho_20.000"
    assert unshifted.folder == alone.folder


def test_a_drop_time_step_equal_to_the_settle_step_is_the_default_drop(tmp_path):
    step = CAMPAIGN["simulation"]["timestep_s"]
    path = study_file(tmp_path, factors=[{"key": "simulation.drop_timestep_s", "label": "dt", "values": [step, 2 * step]},
                                         {"key": "density_kg_m3", "label": "rho", "values": [float(CAMPAIGN_KEYS[0])]}])
    same, doubled = plan(load_study(path), CAMPAIGN, CAMPAIGN_KEYS)
    assert same.folder == f"drops/rho_{CAMPAIGN_KEYS[0]}" and same.drop.levels["dt"] == step
    assert doubled.folder.startswith(STORE_DROPS) and doubled.settings["simulation"]["drop_timestep_s"] == 2 * step
    assert doubled.bed_folder == same.bed_folder == "bed"  # the drops' step leaves the bed as it is


def test_a_table_row_of_lists_is_every_combination_with_its_own_shifts(tmp_path):
    path = study_file(tmp_path, factors=[{"key": "drop.gap_m", "label": "gap", "values": [0.001, 0.01]},
                                         {"key": "density_kg_m3", "label": "rho", "values": [10, 40]}],
                      design={"kind": "table", "rows": [{"gap": [0.001, 0.01], "rho": 10, "dx": [-1, 1]},
                                                        {"gap": 0.01, "rho": [40]}]})
    assert keys(path) == ["gap_0.001__rho_10.000__dx_-1um", "gap_0.001__rho_10.000__dx_1um",
                          "gap_0.01__rho_10.000__dx_-1um", "gap_0.01__rho_10.000__dx_1um",
                          "gap_0.01__rho_40.000__dx_0um"]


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
    ({"factors": [DENSITY], "design": {"kind": "table", "rows": [{"rho": [20, 20]}]}},
     "key 'design.rows.0.rho': "),
    ({"factors": [{"key": "drop.gap_m", "label": "dx", "values": [0.01]}, DENSITY]},
     "key 'factors': the label 'dx' is the release shift's"),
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


# ------------------------------------------------------------------------ where the drops are

CAMPAIGN = workflow_config({})
CAMPAIGN_KEYS = list(pd.read_csv(REPO / "results" / "campaign" / "densities.csv", dtype={"density_key": str})["density_key"])


def planned(path, config=CAMPAIGN, keys=CAMPAIGN_KEYS):
    return {p.drop.key: p for p in plan(load_study(path, config), config, keys)}


def without_base(tmp_path, name):
    """A copy of the shipped study `name` without its base overrides (on config.yaml's settings)."""
    spec = yaml.safe_load(study_path(name).read_text())
    spec.pop("base", None)
    return study_file(tmp_path, name, **{k: v for k, v in spec.items() if k != "description"})


def test_the_height_study_reads_its_paper_gap_row_from_the_campaign_and_keeps_the_rest_in_the_store(tmp_path):
    # On config.yaml's settings (the shipped study pins the path its drops ran: see the next test).
    drops = planned(without_base(tmp_path, "height_density"))
    at_paper_gap = {key: p for key, p in drops.items() if key.startswith("gap_0.001__")}
    assert [p.folder for p in at_paper_gap.values()] == [f"drops/rho_{p.density_key}" for p in at_paper_gap.values()]
    assert all(p.in_campaign and p.trajectory == f"trajectories/rho_{p.density_key}.csv.gz" for p in at_paper_gap.values())
    others = [p for key, p in drops.items() if key not in at_paper_gap]
    assert len(others) == 30 and not any(p.in_campaign for p in others)
    for p in others:
        assert p.folder == f"{STORE_DROPS}/rho_{p.density_key}__{identity.digest({'drop': p.settings, 'density_key': p.density_key})}"
        assert p.trajectory == f"store/trajectories/{Path(p.folder).name}.csv.gz"
    assert len({p.folder for p in others}) == 30
    # A gap changes the drop, not the bed: every drop falls on the campaign's bed.
    assert {p.bed_folder for p in drops.values()} == {"bed"}


def test_a_study_that_pins_the_per_contact_path_reads_the_per_contact_campaigns_drops_from_the_store():
    """The shipped height study ran before the campaign moved to the fast path: its paper-gap
    row is the per-contact campaign's drops, the same folders as per_contact_campaign's."""
    height = {p.density_key: p for key, p in planned(study_path("height_density")).items() if key.startswith("gap_0.001__")}
    per_contact = {p.density_key: p for p in planned(study_path("per_contact_campaign")).values() if not p.twin_only}
    assert len(height) == 10 and not any(p.in_campaign for p in height.values())
    assert all(p.folder == per_contact[key].folder for key, p in height.items())
    # The settings leave out a key at the value its absence means (identity.ABSENT_MEANS).
    assert all("hooke_constants" not in p.settings["liggghts"] and "shared_free_fall" not in p.settings["drop"]
               for p in per_contact.values())
    assert len(per_contact) == 100 and not any(p.in_campaign for p in per_contact.values())


def test_two_studies_that_need_the_same_drop_read_one_folder(tmp_path):
    first = study_file(tmp_path, "first", factors=[{"key": "drop.gap_m", "label": "gap", "values": [0.01, 0.02]},
                                                   {"key": "density_kg_m3", "label": "rho", "values": [20, 30]}])
    # Other labels, another order of factors, a base that restates a campaign value.
    second = study_file(tmp_path, "second", base={"material": {"friction": 0.3}},
                        factors=[{"key": "density_kg_m3", "label": "density", "values": [30, 40]},
                                 {"key": "drop.gap_m", "label": "h", "values": [0.02]}])
    a, b = planned(first), planned(second)
    assert a["gap_0.02__rho_30.000"].folder == b["density_30.000__h_0.02"].folder
    assert a["gap_0.02__rho_30.000"].folder != b["density_40.000__h_0.02"].folder


def test_a_grown_study_keeps_the_folders_of_its_first_drops(tmp_path):
    small = study_file(tmp_path, "small", factors=[{"key": "drop.gap_m", "label": "gap", "values": [0.01]}, DENSITY])
    grown = study_file(tmp_path, "grown", factors=[{"key": "drop.gap_m", "label": "gap", "values": [0.01, 0.03]},
                                                   {**DENSITY, "values": [20.0, 35.0]}])
    before, after = planned(small), planned(grown)
    assert {k: p.folder for k, p in before.items()}.items() <= {k: p.folder for k, p in after.items()}.items()
    assert len(set(p.folder for p in after.values()) - set(p.folder for p in before.values())) == 3


def test_what_a_drop_does_not_read_leaves_its_folder_and_what_the_settle_reads_moves_its_bed(tmp_path):
    factors = [{"key": "drop.gap_m", "label": "gap", "values": [0.01]}, DENSITY]
    plain = planned(study_file(tmp_path, "plain", factors=factors))["gap_0.01__rho_20.000"]
    analysis_only = planned(study_file(tmp_path, "analysis", factors=factors,
                                       base={"models": {"cv_folds": 3}, "drop": {"capped_drops": "keep"}}))
    assert analysis_only["gap_0.01__rho_20.000"].folder == plain.folder
    rougher = planned(study_file(tmp_path, "rough", factors=factors, base={"material": {"friction": 0.5}}))
    rough = rougher["gap_0.01__rho_20.000"]
    assert rough.folder != plain.folder
    assert rough.bed_folder == f"{STORE_BEDS}/{identity.digest(rough.bed_settings)}"
    assert rough.bed_settings["material"]["friction"] == 0.5
    # The drops' own time step is a drop setting, not a settle setting.
    finer = planned(study_file(tmp_path, "finer", factors=factors, base={"simulation": {"drop_timestep_s": 5e-7}}))
    assert finer["gap_0.01__rho_20.000"].bed_folder == "bed" and finer["gap_0.01__rho_20.000"].folder != plain.folder


def test_a_campaign_density_on_independent_beds_is_not_the_study_drop_of_the_shared_bed(tmp_path):
    independent = workflow_config({"campaign": {"beds": "per_drop"}})
    path = study_file(tmp_path, factors=[{"key": "density_kg_m3", "label": "rho", "values": [float(CAMPAIGN_KEYS[0])]}])
    (drop,) = planned(path, independent).values()
    assert not drop.in_campaign and drop.bed_folder.startswith(STORE_BEDS)
    (drop,) = planned(path).values()
    assert drop.in_campaign and drop.folder == f"drops/rho_{CAMPAIGN_KEYS[0]}"


def test_a_study_file_elsewhere_is_found_by_its_path_and_named_by_its_stem(tmp_path):
    path = study_file(tmp_path, "toy_height", factors=[DENSITY])
    assert study_path(str(path)) == path and load_study(path).name == "toy_height"
    with pytest.raises(ConfigError, match="not found"):
        study_path(str(tmp_path / "missing.yaml"))
    with pytest.raises(ConfigError, match="its name must be lower-case"):
        load_study(study_file(tmp_path, "Bad-Name", factors=[DENSITY]))


def test_impact_scaling_needs_a_gap_factor(tmp_path):
    with pytest.raises(ConfigError, match="impact_scaling needs a factor drop.gap_m"):
        load_study(study_file(tmp_path, factors=[DENSITY], analyses=["impact_scaling"]))


def test_the_documented_study_example_plans_as_the_docs_say(tmp_path):
    text = (REPO / "docs" / "studies.md").read_text()
    block = text.split("## A study in 12 lines", 1)[1].split("```yaml\n", 1)[1].split("```", 1)[0]
    assert len(block.strip().splitlines()) <= 15
    path = tmp_path / "friction_density.yaml"
    path.write_text(block)
    drops = planned(path)
    assert len(drops) == 3 * 6 * 3
    assert len({p.bed_folder for p in drops.values()}) == 3  # friction changes the settle: one bed each
    assert "mu_0.3__rho_10.000__dx_-1um" in drops


def test_a_twin_factor_must_be_a_factor_and_not_the_density(tmp_path):
    factors = [{"key": "bed.seed", "label": "seed", "values": [20011]}, DENSITY]
    with pytest.raises(ConfigError, match=r"key 'twins.factors.0': 'sed' is not a factor label"):
        load_study(study_file(tmp_path, factors=factors, twins={"factors": ["sed"]}))
    with pytest.raises(ConfigError, match="a twin has its drop's density"):
        load_study(study_file(tmp_path, factors=factors, twins={"factors": ["rho"]}))
    twinned = planned(study_file(tmp_path, factors=factors, twins={"factors": ["seed"]}))
    assert twinned["seed_20011__rho_20.000"].twin_key == f"seed_{CAMPAIGN['bed']['seed']}__rho_20.000"
    assert twinned[f"seed_{CAMPAIGN['bed']['seed']}__rho_20.000"].twin_only


# ------------------------------------------------------------------------ named levels

HOOKE = {"key": "liggghts.hooke_constants", "label": "hooke", "values": ["per_contact", "per_type_pair"]}


def test_a_key_with_named_choices_takes_its_names_as_levels(tmp_path):
    path = study_file(tmp_path, factors=[HOOKE, DENSITY], twins={"factors": ["hooke"]})
    study = load_study(path)
    drops = study_drops(study)
    assert [d.key for d in drops] == ["hooke_per_contact__rho_20.000", "hooke_per_type_pair__rho_20.000"]
    assert drops[1].levels == {"hooke": "per_type_pair", "rho": 20.0}
    # The config's level is the base level, and the twin of every drop: config.yaml's ...
    assert CAMPAIGN["liggghts"]["hooke_constants"] == "per_type_pair"
    assert base_levels(study) == {"hooke": "per_type_pair"}
    assert {twin.key for twin in study_twins(study).values()} == {"hooke_per_type_pair__rho_20.000"}
    # ... or the study's own base.
    pinned = load_study(study_file(tmp_path, "pinned", factors=[HOOKE, DENSITY], twins={"factors": ["hooke"]},
                                   base={"liggghts": {"hooke_constants": "per_contact"}}))
    assert base_levels(pinned) == {"hooke": "per_contact"}


def without_key(config: dict, dotted: str) -> dict:
    """A copy of config without the dotted key (a config that leaves it to its absent meaning)."""
    section, _, key = dotted.partition(".")
    return {**config, section: {k: v for k, v in config[section].items() if k != key}}


def test_the_named_level_a_config_means_without_the_key_is_the_drop_without_the_factor(tmp_path):
    config = without_key(CAMPAIGN, "liggghts.hooke_constants")
    named = planned(study_file(tmp_path, "named", factors=[HOOKE, DENSITY]), config)
    plain = planned(study_file(tmp_path, "plain", factors=[DENSITY]), config)
    assert named["hooke_per_contact__rho_20.000"].folder == plain["rho_20.000"].folder
    table = named["hooke_per_type_pair__rho_20.000"]
    assert table.folder != plain["rho_20.000"].folder and table.settings["liggghts"]["hooke_constants"] == "per_type_pair"
    # How the drops get their constants leaves the bed as it is: both on the campaign's bed.
    assert table.bed_folder == plain["rho_20.000"].bed_folder == "bed"
    # With the key, its level is the drop without the factor: config.yaml's per_type_pair.
    on_config = planned(study_file(tmp_path, "named", factors=[HOOKE, DENSITY]))
    assert on_config["hooke_per_type_pair__rho_20.000"].folder == planned(study_file(tmp_path, "plain", factors=[DENSITY]))["rho_20.000"].folder


@pytest.mark.parametrize("factor, says", [
    ({"key": "liggghts.hooke_constants", "label": "hooke", "values": [1, 2]},
     "key 'factors.0.values': 'liggghts.hooke_constants' takes one of per_contact, per_type_pair"),
    ({"key": "material.friction", "label": "mu", "values": ["high"]},
     "key 'factors.0.values': 'material.friction' takes numbers"),
    ({"key": "liggghts.hooke_constants", "label": "hooke", "values": ["per_table"]},
     "drop hooke_per_table__rho_20.000: invalid configuration:\n  config key 'liggghts.hooke_constants'"),
])
def test_a_named_level_where_a_number_belongs_or_the_reverse_is_refused(tmp_path, factor, says):
    path = study_file(tmp_path, factors=[factor, DENSITY])
    with pytest.raises(ConfigError) as raised:
        load_study(path)
    assert says in str(raised.value) and str(raised.value).startswith(f"study file {path}: ")


def test_named_levels_read_back_from_a_mixed_table_and_show_as_words():
    mixed = pd.DataFrame({"level": ["per_type_pair", "27.5", "5.0"], "reference_level": ["per_contact", "10.0", "45.0"]})
    typed = study_comparison.typed_levels(mixed)
    assert typed["level"].tolist() == ["per_type_pair", 27.5, 5.0] and typed["reference_level"].tolist()[1:] == [10.0, 45.0]
    numeric = pd.DataFrame({"level": [0.5, 0.25]})
    assert study_comparison.typed_levels(numeric)["level"].dtype == float
    assert display_level("per_type_pair", "liggghts.hooke_constants") == "per type pair"
    assert display_level("0.01", "drop.gap_m") == display_level(0.01, "drop.gap_m") == "10 mm"


def test_a_true_or_false_key_takes_true_and_false_as_levels(tmp_path):
    fall = {"key": "drop.shared_free_fall", "label": "fall", "values": [False, True]}
    path = study_file(tmp_path, factors=[fall, DENSITY])
    study = load_study(path)
    drops = study_drops(study)
    assert [d.key for d in drops] == ["fall_false__rho_20.000", "fall_true__rho_20.000"]
    assert drops[1].levels["fall"] is True and drops[1].overrides == {"drop": {"shared_free_fall": True}}
    assert base_levels(study) == {"fall": True}  # config.yaml's
    config = without_key(CAMPAIGN, "drop.shared_free_fall")
    plain = planned(study_file(tmp_path, "plain", factors=[DENSITY]), config)
    assert planned(path, config)["fall_false__rho_20.000"].folder == plain["rho_20.000"].folder
    with pytest.raises(ConfigError, match="'drop.shared_free_fall' takes true or false"):
        load_study(study_file(tmp_path, "bad", factors=[{**fall, "values": [0, 1]}, DENSITY]))
    assert study_comparison.as_level("True") is True and display_level(True, "drop.shared_free_fall") == "true"


def test_each_engine_reads_each_bed_as_that_engine_has_it(tmp_path):
    """engine x bed.settled_by as factors: a LAMMPS drop on the campaign's bed reads it brought
    into LAMMPS, a LAMMPS-settled bed is a store bed, and a LIGGGHTS drop reads it brought into
    LIGGGHTS; LIGGGHTS on its own bed is the campaign's drop."""
    path = study_file(tmp_path, base={"drop": {"shared_free_fall": False}},
                      factors=[{"key": "simulation.engine", "label": "engine", "values": ["liggghts", "lammps"]},
                               {"key": "bed.settled_by", "label": "bed", "values": ["liggghts", "lammps"]},
                               {"key": "density_kg_m3", "label": "rho", "values": [20.0]}])
    placed = {(p.drop.levels["engine"], p.drop.levels["bed"]): p for p in plan(load_study(path), CAMPAIGN)}
    assert placed["liggghts", "liggghts"].bed_folder == placed["liggghts", "liggghts"].settle_folder == "bed"
    assert (placed["lammps", "liggghts"].bed_folder, placed["lammps", "liggghts"].settle_folder) == ("bed/lammps", "bed")
    own = placed["lammps", "lammps"].settle_folder
    assert own.startswith("store/beds/") and placed["lammps", "lammps"].bed_folder == own
    assert (placed["liggghts", "lammps"].bed_folder, placed["liggghts", "lammps"].settle_folder) == (f"{own}/liggghts", own)
    # One bed LAMMPS settles, whichever engine drops on it.
    assert placed["liggghts", "lammps"].bed_settings == placed["lammps", "lammps"].bed_settings
    assert len({p.folder for p in placed.values()}) == 4