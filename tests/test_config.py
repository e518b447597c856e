"""Configuration: the default and reduced configs load; each bad value is refused with its key."""
import copy

import pytest
import yaml

from penetration.simulation import campaign
from penetration.config import ConfigError, load_config, load_workflow_config, step_counts, validate, workflow_config

pytestmark = pytest.mark.unit

with open("config.yaml") as stream:
    DEFAULT = yaml.safe_load(stream)


def with_value(path, value):
    config = copy.deepcopy(DEFAULT)
    *parents, leaf = path.split(".")
    node = config
    for key in parents:
        node = node[key]
    if value is DELETE:
        del node[leaf]
    else:
        node[leaf] = value
    return config


DELETE = object()


def test_default_and_reduced_configs_are_valid():
    config = load_config("config.yaml")
    assert config["campaign"]["size"] == 100
    assert step_counts(config)["block_steps"] == 50000  # the paper's blocks of 50 000 steps
    assert step_counts(config)["output_steps"] == 500   # a row every 500 steps
    assert load_config("config/reduced.yaml")["bed"]["grain_count"] < 1000


@pytest.mark.parametrize("path, value, key", [
    ("campaign.density_min_kg_m3", -5.0, "campaign.density_min_kg_m3"),
    ("campaign.density_max_kg_m3", 0, "campaign.density_max_kg_m3"),
    ("campaign.density_min_kg_m3", "ten", "campaign.density_min_kg_m3"),
    ("campaign.density_min_kg_m3", 50.0, "campaign.density_min_kg_m3"),  # min > max
    ("campaign.size", 0, "campaign.size"),
    ("campaign.extra_densities_kg_m3", [12.0, -1.0], "campaign.extra_densities_kg_m3.1"),
    ("features.windows_s", [0.0, 0.05], "features.windows_s.0"),
    ("features.windows_s", [0.05, 4.0], "features.windows_s"),  # longer than 60 blocks of 50 ms
    ("features.early_subwindow_fraction", [0.8, 0.6], "features.early_subwindow_fraction"),
    ("features.late_subwindow_fraction", [0.8, 1.2], "features.late_subwindow_fraction.1"),
    ("models.test_fraction", 1.0, "models.test_fraction"),
    ("models.test_fraction", 0, "models.test_fraction"),
    ("drop.block_time_s", 0.0500005, "drop.block_time_s"),  # not a whole number of steps
    ("visual.interval_s", 0.0015005, "visual.interval_s"),  # the movie's frames: whole drop steps
    ("visual.network_interval_s", -0.001, "visual.network_interval_s"),
    ("visual.time_span_s", [0.2, 0.1], "visual.time_span_s"),
    ("visual.colour_by", "temperature", "visual.colour_by"),
    ("simulation.drop_timestep_s", 3e-7, "simulation.output_interval_s"),  # 5e-4 / 3e-7 steps
    ("simulation.drop_timestep_s", -2e-6, "simulation.drop_timestep_s"),
    ("simulation.drop_timestep_s", 2.5e-6, "simulation.drop_timestep_s"),  # 20.5 % of the Rayleigh time
    ("simulation.timestep_s", 5e-6, "simulation.timestep_s"),
    ("material.youngs_modulus_Pa", 5e9, "material.youngs_modulus_Pa"),
    ("material.youngs_modulus_Pa", 1e6, "material.youngs_modulus_Pa"),  # LIGGGHTS: >= 5e6 in SI
    ("bed.seed", 17, "bed.seed"),
    ("drop.placement", "above", "drop.placement"),
    ("material.friction", DELETE, "material"),  # missing key
    ("results_dir", "results; rm -rf /", "results_dir"),
    ("campaign.beds", "each_drop", "campaign.beds"),
    ("campaign.beds", 0, "campaign.beds"),
    ("campaign.beds", 101, "campaign.beds"),  # more beds than drops
    ("campaign.beds", 5, "campaign.beds"),  # 4 training beds cannot fill 5 bed-wise CV folds
    # NaN and infinity pass every schema bound (each comparison with NaN is false): refused by name.
    ("material.friction", float("nan"), "material.friction"),
    ("simulation.timestep_s", float("nan"), "simulation.timestep_s"),
    ("bed.max_settle_time_s", float("inf"), "bed.max_settle_time_s"),
    ("campaign.density_max_kg_m3", float("inf"), "campaign.density_max_kg_m3"),
    ("features.windows_s", [0.02, float("nan")], "features.windows_s[1]"),
    ("models.cv_folds", 41, "models.cv_folds"),  # 80 training drops: a fold of one drop has no R^2
    ("bed.grain_count", 1_000_000_000, "bed.grain_count"),  # std::bad_alloc in the settle before
    ("bed.grain_count", 3800, "bed.grain_count"),  # just above what random insertion can place
    ("bed.insert_height_m", 0.002, "bed.insert_height_m"),  # below 1.01 r_max + one diameter
    ("drop.snapshot_time_s", 0.06, "drop.snapshot_time_s"),  # after the first block of 50 ms
    ("prediction_intervals.confidence_levels", [0.9, 1.0], "prediction_intervals.confidence_levels.1"),
    ("prediction_intervals.confidence_levels", [0.9, 0.4], "prediction_intervals.confidence_levels.1"),  # CV+ ends cross
    ("prediction_intervals.calibration_fraction", 0.1, "prediction_intervals.calibration_fraction"),  # 8 < 9 at 90 %
    ("prediction_intervals.cv_plus_folds", 81, "prediction_intervals.cv_plus_folds"),  # 80 training drops
    ("models.gaussian_process.length_scales", ["anisotropic"], "models.gaussian_process.length_scales.0"),
    ("models.k_nearest_neighbours.n_neighbors", [0], "models.k_nearest_neighbours.n_neighbors.0"),
])
def test_bad_values_are_refused_naming_the_key(path, value, key):
    with pytest.raises(ConfigError) as error:
        validate(with_value(path, value))
    assert f"'{key}" in str(error.value)


def test_shipped_configs_are_valid_and_independent_beds_is_one_bed_per_drop():
    assert load_config("config.yaml")["campaign"]["beds"] == "shared"
    with open("config/independent_beds.yaml") as stream:
        independent = load_config("config.yaml", yaml.safe_load(stream))  # merged as --configfile is
    assert independent["campaign"]["beds"] == "per_drop"
    assert independent["campaign"]["seed"] == DEFAULT["campaign"]["seed"]  # twins of the shared drops
    assert validate(with_value("campaign.beds", 20))["campaign"]["beds"] == 20  # 16 training beds, 5 folds


def test_misspelled_key_is_refused():
    config = copy.deepcopy(DEFAULT)
    config["drop"]["stop_sped_m_s"] = 0.01
    with pytest.raises(ConfigError, match="stop_sped_m_s"):
        validate(config)


def test_defaults_are_filled():
    config = copy.deepcopy(DEFAULT)
    del config["figures"]
    assert validate(config)["figures"]["dpi"] == 150


def test_density_draw_is_seeded_uniform_and_keyed():
    table = campaign.campaign_table(DEFAULT["campaign"])
    again = campaign.campaign_table(DEFAULT["campaign"])
    assert table.equals(again) and len(table) == 100
    assert table.density_kg_m3.between(10, 45).all()
    assert all(campaign.density_key(rho) == key for rho, key in zip(table.density_kg_m3, table.density_key))


@pytest.mark.parametrize("key", ["27.1", "27.125;ls", "-3.000", "1e2.000", "27,125"])
def test_density_keys_must_be_plain_numbers(key):
    with pytest.raises(ValueError, match="not a plain number"):
        campaign.parse_density_key(key)


def test_drops_may_run_with_their_own_time_step():
    from penetration.simulation.steps import drop_stage
    config = validate(with_value("simulation.drop_timestep_s", 2e-6))
    drops = drop_stage(config)
    assert drops["simulation"]["timestep_s"] == 2e-6
    assert config["simulation"]["timestep_s"] == 1e-6  # the settle's, not modified
    assert step_counts(drops)["block_steps"] == 25000 and step_counts(drops)["output_steps"] == 250
    assert step_counts(config)["settle_check_steps"] == 10000  # the settle keeps its own step
    default = validate(with_value("simulation.drop_timestep_s", None))
    assert drop_stage(default)["simulation"]["timestep_s"] == default["simulation"]["timestep_s"]


def test_rayleigh_time_is_the_one_liggghts_reports():
    from penetration.config import rayleigh_time_s
    # fix check/timestep/gran printed dt / t_Rayleigh = 0.08204857 at dt = 1e-6 s for the default bed
    assert 1e-6 / rayleigh_time_s(load_config("config.yaml")) == pytest.approx(0.08204857, rel=1e-4)


def test_a_run_whose_time_step_exceeded_its_limit_fails(tmp_path):
    """fix check/timestep/gran only warns; the runner turns an exceeded limit into an error."""
    from penetration.simulation import liggghts
    config = load_config("config.yaml")
    log = ("    Step    Atoms             ke           vmax       dtcheck[       dtcheck[ \n"
           "       0     2700              0              0     0.08204857    0.012 \n"
           "   10000     2700           1e-3            0.2     0.08204857    {hertz} \n"
           "Loop time of 4.2 on 1 procs for 10000 steps with 2700 atoms\n")
    fractions = liggghts._timestep_fractions(log.format(hertz=0.05), config, tmp_path / "x.log")
    assert fractions == {"timestep_rayleigh_fraction_max": 0.08204857, "timestep_hertz_fraction_max": 0.05}
    with pytest.raises(liggghts.LiggghtsError, match=r"25\.0 % of the Hertz time .*timestep_limit_hertz_fraction"):
        liggghts._timestep_fractions(log.format(hertz=0.25), config, tmp_path / "x.log")


def test_the_insertion_limit_admits_the_shipped_beds_with_room():
    # The full bed covers 0.40 of its insertion region; the limit is random insertion's 0.547.
    config = with_value("bed.grain_count", 3700)
    validate(config)  # below the limit of 3715 grains for this region
    assert "at most 3715 grains" in str(pytest.raises(ConfigError, validate,
                                                      with_value("bed.grain_count", 3716)).value)


@pytest.mark.parametrize("text, says", [
    (None, "No such file or directory"),
    ("bed: [1,\n", "line 2: not valid YAML"),
    ("- just\n- a list\n", "a mapping of sections expected"),
])
def test_an_unreadable_config_file_is_one_line_naming_it(tmp_path, text, says):
    path = tmp_path / "config.yaml"
    if text is not None:
        path.write_text(text)
    with pytest.raises(ConfigError) as error:
        load_config(path)
    message = str(error.value)
    assert message.startswith(f"config file {path}") and says in message and "\n" not in message


def test_a_shared_free_fall_needs_two_blocks():
    with pytest.raises(ConfigError, match="'drop.shared_free_fall' and 'drop.max_blocks' \\(1\\)"):
        workflow_config({"drop": {"shared_free_fall": True, "max_blocks": 1}})
    assert "shared_free_fall" not in workflow_config({"drop": {"shared_free_fall": False}})["drop"]
    assert "hooke_constants" not in workflow_config({"liggghts": {"hooke_constants": "per_contact"}})["liggghts"]


def test_a_config_file_loads_for_the_tools_as_snakemake_merges_it(tmp_path):
    # config/big.yaml spells out its sections but not the contact path: Snakemake merges it onto
    # config.yaml, so it runs config.yaml's path, not the one a key left out means on its own.
    big = load_workflow_config("config/big.yaml")
    assert big["liggghts"]["hooke_constants"] == DEFAULT["liggghts"]["hooke_constants"] == "per_type_pair"
    assert big["drop"]["shared_free_fall"] is DEFAULT["drop"]["shared_free_fall"] is True
    assert big["bed"]["grain_count"] == 27000
    assert "hooke_constants" not in load_config("config/big.yaml")["liggghts"]  # alone: per contact
    overlay = tmp_path / "overlay.yaml"
    overlay.write_text("results_dir: elsewhere\ndrop: {max_blocks: 9}\n")
    merged = load_workflow_config(overlay, overrides={"drop": {"stop_speed_m_s": 0.02}})
    assert merged == workflow_config({"results_dir": "elsewhere", "drop": {"max_blocks": 9, "stop_speed_m_s": 0.02}})
    with pytest.raises(ConfigError):
        load_config(overlay)  # an overlay is not a config on its own


def test_the_lammps_campaign_drops_on_the_campaigns_own_bed_and_refuses_what_lammps_cannot_do():
    from penetration.simulation import engines, identity
    campaign, on_lammps = load_workflow_config("config.yaml"), load_workflow_config("config/lammps.yaml")
    # The same settle (the bed LIGGGHTS settles, seeded: the shipped one), other drops, read from
    # the bed brought into LAMMPS.
    assert identity.settle_settings(on_lammps) == identity.settle_settings(campaign)
    assert identity.drop_settings(on_lammps) != identity.drop_settings(campaign)
    assert engines.drop_bed_folder("bed", on_lammps) == "bed/lammps"
    assert engines.drop_bed_folder("beds/bed_003", campaign) == "beds/bed_003"
    settled = load_workflow_config("config/lammps.yaml", overrides={"bed": {"settled_by": "lammps"}})
    assert engines.drop_bed_folder("bed", settled) == "bed"
    assert identity.settle_settings(settled) != identity.settle_settings(campaign)
    # Written out at its default, the engine leaves every shipped drop's settings as they are.
    assert identity.drop_settings(workflow_config({"simulation": {"engine": "liggghts"}})) == \
        identity.drop_settings(workflow_config({}))
    with pytest.raises(ConfigError, match="'simulation.engine' \\(lammps\\) and 'drop.shared_free_fall'"):
        workflow_config({"simulation": {"engine": "lammps"}})  # config.yaml shares the fall
    # LIGGGHTS drops on a bed LAMMPS settled read it brought into LIGGGHTS (rule export_bed).
    exported = workflow_config({"bed": {"settled_by": "lammps"}})
    assert engines.drop_bed_folder("store/beds/abc", exported) == "store/beds/abc/liggghts"
    assert identity.settle_settings(exported) == identity.settle_settings(settled)
    with pytest.raises(ConfigError, match="'liggghts.mpi_ranks'"):
        workflow_config({"simulation": {"engine": "lammps"}, "drop": {"shared_free_fall": False},
                         "liggghts": {"mpi_ranks": 2, "mpirun": "mpirun"}})
