"""Extending the study in one place: a feature added to the registry alone (vocabulary.FEATURES)
reaches the dataset, the figures and the report's macros; a figure added to the figure table
alone gets its rule and its place in the report (the PDF test is in test_figures_report.py).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import fake_results
from adapter_calls import run_adapter
from penetration import vocabulary
from penetration.publish import figure_table
from penetration.publish import report
from penetration.publish.report import parse_macros

pytestmark = pytest.mark.integration

REPO = Path(__file__).resolve().parents[1]

# y at half the window: y(T/2), in the registry's terms.
TOY_FEATURE = vocabulary.Feature(
    "y_half_m", "YHalf",
    symbol=lambda w: f"y_{{{w.time(0.5)}}}",
    definition=lambda w: f"intruder height (centre) at $t={w.ms(0.5)}$~ms",
    interpretation="how far it has sunk half-way through the window",
    unit="mm", scale=vocabulary.MM_PER_M,
    compute=lambda d: d.value("y_m", 0.5 * d.end_s),
    si_unit="m", meaning="height of the intruder's centre at t = window_s / 2")


@pytest.fixture
def toy_feature():
    vocabulary.register_feature(TOY_FEATURE)
    try:
        yield TOY_FEATURE
    finally:
        vocabulary.unregister_feature(TOY_FEATURE.column)


@pytest.fixture
def toy_tree(tmp_path, toy_feature):
    made = fake_results.make_fake_results(tmp_path, n_drops=12, all_snapshots=False)
    return tmp_path, made["config"]


def _build_dataset(root: Path, config: dict) -> None:
    """The real dataset stage over the fake tree, through rule build_dataset's adapter."""
    keys = list(pd.read_csv(root / "campaign" / "densities.csv", dtype={"density_key": str})["density_key"])
    run_adapter(
        "build_dataset",
        input={"campaign": root / "campaign" / "densities.csv", "grains": [root / "bed" / "grains.csv"],
               "beds": [root / "bed" / "bed.json"],
               "trajectories": [root / "trajectories" / f"rho_{k}.csv.gz" for k in keys],
               "stops": [root / "drops" / f"rho_{k}" / "stop.json" for k in keys]},
        output={"drops": root / "dataset" / "drops.csv", "features": root / "dataset" / "features.csv",
                "summary": root / "dataset" / "summary.json"},
        params={"settings": {name: config[name] for name in ("features", "simulation", "drop")},
                "bed_dirs": ["bed"]},
        log={"log": root / "logs" / "build_dataset.log"})


def test_a_registered_feature_is_computed_into_features_csv(toy_tree):
    root, config = toy_tree
    _build_dataset(root, config)
    features = pd.read_csv(root / "dataset" / "features.csv", dtype={"density_key": str})
    assert list(features.columns[-len(vocabulary.FEATURES):]) == vocabulary.FEATURE_COLUMNS
    assert vocabulary.FEATURE_COLUMNS[-1] == "y_half_m"
    # By hand: y at T/2 of each drop is its trajectory interpolated there.
    for row in features.sample(4, random_state=1).itertuples():
        trajectory = pd.read_csv(root / "trajectories" / f"rho_{row.density_key}.csv.gz")
        expected = np.interp(row.window_s / 2, trajectory["time_s"], trajectory["y_m"])
        assert row.y_half_m == pytest.approx(expected, rel=0, abs=1e-12)
        assert row.y_half_m > row.y_m  # still sinking: higher at T/2 than at T


def test_a_registered_feature_is_drawn_in_the_feature_figures(toy_tree):
    root, config = toy_tree
    spec = figure_table.figure("correlation")
    keys = list(pd.read_csv(root / "campaign" / "densities.csv", dtype={"density_key": str})["density_key"])
    inputs = figure_table.resolve_inputs(spec, str(root), figure_table.placeholders(config, keys), keys)
    fig, _ = spec.drawing_function()(inputs, figure_table.settings(config, spec.params))
    labels = {tick.get_text() for ax in fig.axes for tick in ax.get_xticklabels()}
    assert r"$y_{25\,\mathrm{ms}}$" in labels  # the toy's symbol at T = 50 ms
    assert r"$y_{50\,\mathrm{ms}}$" in labels


def test_a_registered_feature_gets_report_macros(toy_tree):
    root, config = toy_tree
    models = root / "models" / f"window_{round(config['features']['main_window_s'] * 1000):03d}ms"
    generated = root / "report" / "generated"
    run_adapter(
        "tex_inputs",
        input={"metrics": models / "metrics.json", "predictions": models / "predictions.csv",
               "importances": models / "importances.csv", "subsets": models / "subsets.csv",
               "sweep": root / "models" / "sweep.csv", "drops": root / "dataset" / "drops.csv",
               "features": root / "dataset" / "features.csv", "bed": root / "bed" / "bed.json",
               "stops": sorted((root / "drops").glob("rho_*/stop.json"))},
        output={name: generated / f"{name}.tex"
                for name in report.GENERATED_FILES},
        params={"settings": config}, log={"log": root / "logs" / "tex_inputs.log"})
    macros = parse_macros((generated / "numbers.tex").read_text())
    assert macros["FeatYHalf"] == r"\ensuremath{y_{25\,\mathrm{ms}}}"
    table = pd.read_csv(root / "dataset" / "features.csv")
    assert "CorrLabelYHalf" in macros and "ForestImportanceYHalf" in macros
    assert "y_{25\\,\\mathrm{ms}}" in (generated / "table_features").with_suffix(".tex").read_text()
    assert table["y_half_m"].notna().all()


def test_a_subset_may_name_a_registered_feature_and_no_other(toy_feature):
    from penetration.config import ConfigError, check_consistency, load_config
    config = load_config(REPO / "config.yaml")
    config["models"]["subsets"]["with_toy"] = ["y_m", "y_half_m"]
    check_consistency(config)  # the registry is the only place the feature was added
    config["models"]["subsets"]["typo"] = ["y_m", "y_hlaf_m"]
    with pytest.raises(ConfigError, match=r"models\.subsets\.typo.*y_hlaf_m"):
        check_consistency(config)


def test_every_shipped_config_subset_names_registered_features():
    for path in [REPO / "config.yaml", *sorted((REPO / "config").glob("*.yaml"))]:
        config = fake_results.load_config(path)
        for name, columns in config.get("models", {}).get("subsets", {}).items():
            assert set(columns) <= set(vocabulary.FEATURE_COLUMNS), f"{path.name}: models.subsets.{name}"


def test_a_figure_added_to_the_table_gets_a_rule_and_a_report_input(tmp_path):
    from snakemake.api import SnakemakeApi
    from snakemake.settings.types import ConfigSettings, OutputSettings, ResourceSettings, StorageSettings

    toy = figure_table.FigureSpec("toy_depth_vs_density", lambda inputs, params: None,
                                  {"drops": "dataset/drops.csv", "bed": "bed/bed.json"},
                                  params=("window_s",), section="assessment")
    figure_table.register_figure(toy)
    try:
        with SnakemakeApi(OutputSettings(quiet={"all"})) as api:
            workflow = api.workflow(
                snakefile=REPO / "Snakefile", resource_settings=ResourceSettings(),
                config_settings=ConfigSettings(configfiles=[REPO / "config" / "reduced.yaml"],
                                               config={"results_dir": str(tmp_path)}),
                storage_settings=StorageSettings(), workdir=REPO)
            rules = {rule.name: rule for rule in workflow._workflow.rules}
    finally:
        figure_table.unregister_figure(toy.name)
    rule = rules["figure_toy_depth_vs_density"]
    assert rule.input["drops"] == f"{tmp_path}/dataset/drops.csv"
    assert str(rule.output["pdf"]) == f"{tmp_path}/figures/toy_depth_vs_density.pdf"
    assert rule.params["figure"] == toy.name and "window_s" in rule.params.keys()
    assert f"{tmp_path}/figures/toy_depth_vs_density.pdf" in list(rules["report"].input)
    assert str(REPO / "report" / "figures" / "toy_depth_vs_density.tex") in list(rules["report"].input)
    assert figure_table.figure_list_tex().count("toy_depth_vs_density") == 0  # unregistered again
