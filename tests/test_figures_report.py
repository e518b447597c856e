"""Figures and report stage on a fake results tree (tests/fake_results.py), without Snakemake.

Every figure is drawn through penetration.publish.paper_figures exactly as the scripts do, the TeX inputs
through penetration.publish.report; numbers.tex is checked against metrics.json, and, where latexmk
exists, the PDF is built as the `report` rule builds it and read back with pdftotext.
"""
from __future__ import annotations

import json
import os
import re
import shutil
import struct
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import fake_results
from adapter_calls import run_adapter
from penetration.release import VERSION
from penetration.operations import costs
from penetration.publish import assessment_report as beyond_report
from penetration.publish import bed_report as beds_report
from penetration.publish import force_chain_report
from penetration.publish import interval_report
from penetration.publish import paper_figures as plotting
from penetration.publish import figure_table, report
from penetration.analysis.dataset import density_key_of_path, load_stop
from penetration.simulation.campaign import pick_density_key
from penetration.vocabulary import feature_quantities, read_drops

pytestmark = pytest.mark.integration

REPO = Path(__file__).resolve().parent.parent
REPORT_SOURCE = REPO / "report" / "report.tex"
REPORT_SECTIONS = sorted((REPO / "report" / "sections").glob("*.tex"))


# ----------------------------------------------------------------------------------- fixtures

def _draw_figures(root: Path, config: dict, sections: tuple[str, ...]) -> dict[str, tuple[Path, Path]]:
    """Every figure-table entry of `sections`, drawn by the real adapter (workflow/scripts/
    figure.py) with the inputs and params that the generated rule gives it."""
    keys = list(pd.read_csv(root / "campaign" / "densities.csv", dtype={"density_key": str})["density_key"])
    values = figure_table.placeholders(config, keys)
    paths = {}
    for spec in figure_table.FIGURES:
        if spec.section not in sections:
            continue
        pdf, png = root / "figures" / f"{spec.name}.pdf", root / "figures" / f"{spec.name}.png"
        run_adapter("figure", input=figure_table.resolve_inputs(spec, str(root), values, keys),
                    output={"pdf": pdf, "png": png},
                    params={"figure": spec.name, "dpi": config["figures"]["dpi"],
                            **figure_table.settings(config, spec.params)},
                    log={"log": root / "logs" / "figures" / f"{spec.name}.log"})
        paths[spec.name] = (pdf, png)
    return paths


def _draw_all_figures(root: Path, config: dict) -> dict[str, tuple[Path, Path]]:
    """The campaign's figures (the table's results and appendix sections), as the rules draw them."""
    table, _ = _costs(root, config)
    (root / "benchmarks").mkdir(parents=True, exist_ok=True)
    table.to_csv(root / "benchmarks" / "drop_costs.csv", index=False)  # what rule campaign_costs writes
    return _draw_figures(root, config, ("results", "appendix"))


def _costs(root: Path, config: dict):
    """What rule campaign_costs computes."""
    stop_paths = sorted((root / "drops").glob("rho_*/stop.json"))
    stops = {density_key_of_path(p): load_stop(p) for p in stop_paths}
    benchmarks = {density_key_of_path(p): costs.read_benchmark(p)
                  for p in sorted((root / "benchmarks" / "drops").glob("rho_*.tsv"))}
    table = costs.drop_costs(stops, benchmarks)
    bed = json.loads((root / "bed" / "bed.json").read_text())
    totals = costs.summary(table, [costs.read_benchmark(root / "benchmarks" / "bed" / "settle.tsv")],
                           bed["grain_count"], config["simulation"]["timestep_s"])
    return table, totals


def _load_report_data(root: Path, config: dict) -> report.ReportData:
    """What rule tex_inputs reads."""
    window_ms = round(config["features"]["main_window_s"] * 1000)
    models = root / "models" / f"window_{window_ms:03d}ms"
    return report.load_report_data(
        config, metrics=models / "metrics.json", sweep=root / "models" / "sweep.csv",
        subsets=models / "subsets.csv", importances=models / "importances.csv",
        predictions=models / "predictions.csv", drops=root / "dataset" / "drops.csv",
        features=root / "dataset" / "features.csv", bed=root / "bed" / "bed.json",
        stops=sorted((root / "drops").glob("rho_*/stop.json")))


def _write_tex_inputs(root: Path, config: dict) -> dict[str, Path]:
    data = _load_report_data(root, config)
    outputs = {name: root / "report" / "generated" / f"{name}.tex"
               for name in report.GENERATED_FILES}
    report.write_tex_inputs(data, outputs)
    outputs["costs"] = root / "report" / "generated" / "costs.tex"
    outputs["costs"].write_text(costs.costs_tex(*_costs(root, config)))
    return outputs


def _load_beyond_data(root: Path, config: dict, paths: dict) -> beyond_report.BeyondData:
    """What rule tex_assessment reads."""
    window_ms = round(config["features"]["main_window_s"] * 1000)
    return beyond_report.load_beyond_data(
        paths["config"], kd_fit=paths["fit"], kd_comparison=paths["comparison"],
        extrapolation=paths["extrapolation"], extrapolation_details=paths["details"],
        bootstrap=paths["bootstrap"], kfold=paths["kfold"], curve=paths["curve"],
        noise=paths["noise"], metrics=root / "models" / f"window_{window_ms:03d}ms" / "metrics.json")


def _load_beds(paths: dict) -> tuple:
    """What rule tex_independent_beds reads: summary, scores, bootstrap, ranking."""
    return (json.loads(paths["beds_summary"].read_text()), pd.read_csv(paths["beds_scores"]),
            pd.read_csv(paths["beds_bootstrap"]), pd.read_csv(paths["beds_ranking"]))


def _write_beyond_tex(root: Path, config: dict, paths: dict) -> dict[str, Path]:
    data = _load_beyond_data(root, config, paths)
    outputs = {name: root / "report" / "generated" / f"{name}.tex"
               for name in (*beyond_report.GENERATED_FILES, *beds_report.BEDS_TEX_NAMES,
                            *force_chain_report.FORCE_CHAIN_TEX_NAMES)}
    beyond_report.write_beyond_tex(data, outputs)
    beds_report.write_beds_tex(*_load_beds(paths), outputs)
    # What rule tex_prediction_intervals writes.
    outputs.update({name: root / "report" / "generated" / f"{name}.tex" for name in interval_report.INTERVAL_TEX_NAMES})
    interval_report.write_interval_tex(pd.read_csv(paths["interval_coverage"]), pd.read_csv(paths["interval_models"]),
                                       json.loads(paths["interval_summary"].read_text()), outputs)
    # What rule tex_force_chains writes.
    force_chain_report.write_force_chains_tex(
        json.loads(paths["network_summary"].read_text()), pd.read_csv(paths["network_drops"], dtype={"density_key": str}),
        [json.loads(path.read_text()) for path in paths["network_records"]],
        paths["config"]["visual"]["loaded_excess_factor"], outputs)
    return outputs


def _beyond(root: Path, config: dict, members: bool) -> dict:
    paths = fake_results.make_fake_beyond(root, config, members=members)
    return {"paths": paths, "figures": _draw_figures(root, paths["config"], ("assessment",)),
            "tex": _write_beyond_tex(root, config, paths)}


@pytest.fixture(scope="module")
def full_tree(tmp_path_factory):
    """The default campaign (100 drops, nine windows), figures and TeX inputs."""
    root = tmp_path_factory.mktemp("results")
    made = fake_results.make_fake_results(root, all_snapshots=False)
    config = made["config"]
    config["figures"] = {**config["figures"], "dpi": 100}  # PNG resolution does not matter here
    return {"root": root, "config": config, "figures": _draw_all_figures(root, config),
            "tex": _write_tex_inputs(root, config), "beyond": _beyond(root, config, True)}


@pytest.fixture(scope="module")
def reduced_tree(tmp_path_factory):
    """The reduced config (8 drops, 3 windows, 2 test drops): small-sample edge cases."""
    root = tmp_path_factory.mktemp("reduced")
    config = fake_results.load_config(REPO / "config" / "reduced.yaml")
    base = fake_results.load_config()
    for section, values in base.items():  # keys the reduced file leaves to the defaults
        if isinstance(values, dict):
            config[section] = {**values, **config.get(section, {})}
    made = fake_results.make_fake_results(root, config, all_snapshots=False)
    return {"root": root, "config": made["config"],
            "figures": _draw_all_figures(root, made["config"]),
            "tex": _write_tex_inputs(root, made["config"]),
            "beyond": _beyond(root, made["config"], False)}


def _png_size(path: Path) -> tuple[int, int]:
    header = path.read_bytes()[:24]
    assert header[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    return struct.unpack(">II", header[16:24])


# -------------------------------------------------------------------------------- figures

FIGURE_NAMES = [spec.name for spec in figure_table.FIGURES if spec.section in ("results", "appendix")]


@pytest.mark.parametrize("name", FIGURE_NAMES)
def test_every_figure_is_written_as_pdf_and_png(full_tree, name):
    pdf, png = full_tree["figures"][name]
    assert pdf.read_bytes()[:5] == b"%PDF-" and pdf.stat().st_size > 8_000
    width, height = _png_size(png)
    assert width > 350 and height > 250 and png.stat().st_size > 10_000
    # No temporary file of the atomic write is left behind.
    assert not list(pdf.parent.glob(".*.tmp"))


def test_figures_survive_a_small_campaign(reduced_tree):
    for pdf, png in reduced_tree["figures"].values():
        assert pdf.stat().st_size > 5_000
        _png_size(png)


def test_scaled_formatter_shows_si_values_in_display_units():
    formatter = plotting.ScaledFormatter(1e3)
    assert formatter.format_ticks([0.010, 0.015, 0.020]) == ["10", "15", "20"]
    assert formatter.format_ticks([0.0, 0.0025, 0.005]) == ["0.0", "2.5", "5.0"]
    assert formatter.format_ticks([-0.002, 0.0]) == ["\N{MINUS SIGN}2", "0"]


def test_feature_symbols_follow_the_window():
    at_50 = feature_quantities(0.05, (0.6, 0.8), (0.8, 1.0))
    assert at_50["y_m"].symbol == r"y_{50\,\mathrm{ms}}"
    assert at_50["ay_early_m_s2"].symbol == r"a_{y,30\mathrm{-}40\,\mathrm{ms}}"
    at_25 = feature_quantities(0.025, (0.6, 0.8), (0.8, 1.0))
    assert at_25["ay_late_m_s2"].symbol == r"a_{y,20\mathrm{-}25\,\mathrm{ms}}"


def test_kde_is_skipped_for_constant_values():
    grid = np.linspace(-1, 1, 11)
    assert plotting.gaussian_kde_curve(np.full(10, 0.3), grid) is None
    density = plotting.gaussian_kde_curve(np.random.default_rng(0).normal(size=200), grid)
    assert density is not None and np.all(density > 0)


def test_schematic_drop_choice():
    keys = ["10.500", "44.600", "27.125"]
    assert pick_density_key(keys, "max") == "44.600"
    assert pick_density_key(keys, "min") == "10.500"
    assert pick_density_key(keys, 30) == "27.125"


# ----------------------------------------------------------------------------- TeX inputs

def _macros(tree) -> dict[str, str]:
    return report.parse_macros(tree["tex"]["numbers"].read_text())


def test_numbers_equal_the_metrics(full_tree):
    macros = _macros(full_tree)
    window_ms = round(full_tree["config"]["features"]["main_window_s"] * 1000)
    metrics = json.loads((full_tree["root"] / "models" / f"window_{window_ms:03d}ms"
                          / "metrics.json").read_text())
    assert macros["NTrain"] == str(metrics["n_train"])
    assert macros["NTest"] == str(metrics["n_test"])
    for model, prefix in (("ridge", "Ridge"), ("random_forest", "Forest")):
        scores = metrics["models"][model]
        assert macros[f"{prefix}TestRsq"] == report.fmt_r2(scores["test_r2"])
        assert macros[f"{prefix}CVRsq"] == report.fmt_r2(scores["cv_r2_mean"])
        assert macros[f"{prefix}CVRsqStd"] == report.fmt_r2(scores["cv_r2_std"])
        assert macros[f"{prefix}TrainRsq"] == report.fmt_r2(scores["train_r2"])
        assert macros[f"{prefix}TestMAEMm"] == report.fmt_mm(scores["test_mae_m"])
        assert macros[f"{prefix}TestRMSEMm"] == report.fmt_mm(scores["test_rmse_m"])
        assert macros[f"{prefix}WithinTenPercent"] == report.fmt_percent(
            scores["fraction_within_10pct"])
        # The plain-number check, independent of the formatter.
        assert float(macros[f"{prefix}TestRsq"].replace("\\ensuremath{", "").rstrip("}")) == \
            pytest.approx(scores["test_r2"], abs=5e-4)


def test_numbers_equal_the_other_artifacts(full_tree):
    macros = _macros(full_tree)
    root = full_tree["root"]
    drops = read_drops(root / "dataset" / "drops.csv")
    bed = json.loads((root / "bed" / "bed.json").read_text())
    sweep = pd.read_csv(root / "models" / "sweep.csv")
    assert macros["NDrops"] == str(len(drops))
    assert macros["NIncluded"] == str(int(drops["included"].sum()))
    assert macros["BedYSupMm"] == f"{bed['y_sup_m'] * 1e3:.3f}"
    assert macros["BedGrainCount"] == str(bed["grain_count"])
    assert macros["ContactGeomMeanMs"] == f"{drops['contact_time_geometric_s'].mean() * 1e3:.2f}"
    for row in sweep.itertuples():
        name = {"ridge": "Ridge", "random_forest": "Forest"}[row.model]
        words = report.window_words(row.window_s)
        assert macros[f"Sweep{name}TestRsq{words}"] == report.fmt_r2(row.test_r2)
    used = drops[drops["included"]]
    assert macros["LabelMaxMm"] == f"{used['penetration_depth_m'].max() * 1e3:.1f}"
    # The paper's numbers are macros too.
    assert macros["PaperForestTestRsq"] == "0.951"
    assert macros["PaperContactMeanMs"] == "26.16"


def test_generated_tables(full_tree):
    metrics_table = full_tree["tex"]["table_metrics"].read_text()
    assert metrics_table.count(r"\\") == 3 and "Random Forest" in metrics_table
    features_table = full_tree["tex"]["table_features"].read_text()
    assert all(q.symbol in features_table
               for q in feature_quantities(0.05).values())
    comparison = full_tree["tex"]["table_comparison"].read_text()
    for needle in ("0.899", "0.951", "26.16", "Window sweep", "Pearson", "Contact time"):
        assert needle in comparison
    assert r"\begin{tabular}" in comparison and r"\end{tabular}" in comparison


def _generated_numbers(tree) -> list[str]:
    """The texts of the five generated files of macros and flags."""
    return [tree["tex"]["numbers"].read_text(),
            tree["beyond"]["tex"]["beyond_numbers"].read_text(),
            tree["beyond"]["tex"]["beyond_beds_numbers"].read_text(),
            tree["beyond"]["tex"]["force_chains_numbers"].read_text(),
            tree["beyond"]["tex"]["intervals_numbers"].read_text()]


def _defined_in_report_tex() -> set[str]:
    """Macros report/report.tex and the sections define themselves."""
    texts = [REPORT_SOURCE.read_text(), *(path.read_text() for path in REPORT_SECTIONS)]
    pattern = r"\\(?:new|provide)command\{\\([A-Za-z]+)\}|\\def\\([A-Za-z]+)"
    return {name for text in texts for match in re.findall(pattern, text) for name in match if name}


def test_sections_use_defined_macros_and_flags(full_tree, reduced_tree):
    """Every \\if<Name> of report/report.tex and report/sections/*.tex is a flag of the
    generated files (an undefined one would break the nesting of the branches it is skipped
    in), every macro the sections quote is defined, and every flag written is used."""
    sources = [REPORT_SOURCE, *REPORT_SECTIONS]
    used_flags = {name for path in sources
                  for name in re.findall(r"\\if([A-Z][A-Za-z]*)", path.read_text())}
    used_macros = {name for path in REPORT_SECTIONS
                   for name in re.findall(r"\\([A-Z][A-Za-z]+)", _without_flags(path.read_text()))}
    for tree in (full_tree, reduced_tree):
        texts = _generated_numbers(tree)
        # The cost appendix's file holds a table besides its macros and flags.
        flags = {name for text in [*texts, tree["tex"]["costs"].read_text()] for name in report.parse_flags(text)}
        macros = {name for text in texts for name in report.parse_macros(text)}
        assert used_flags <= flags, used_flags - flags
        assert flags <= used_flags, flags - used_flags
        assert used_macros <= macros | _defined_in_report_tex(), \
            used_macros - macros - _defined_in_report_tex()


def _without_flags(text: str) -> str:
    """Text without its \\if<Name> conditionals and comments."""
    text = re.sub(r"%.*", "", text)
    return re.sub(r"\\if[A-Z][A-Za-z]*", "", text)


def _words(text: str) -> str:
    """Text without math, TeX commands and comments: what is left to read as words."""
    return re.sub(r"\$[^$]*\$|\\[A-Za-z@]+|%.*|[{}]", " ", text)


# A macro value may be a label of a few words; the simulation code's version banner is data.
LABEL_WORDS = 3
BANNERS = {"BedCodeVersion", "BedSourceCodeVersion", "DropCodeVersion"}


def test_generated_files_hold_no_prose(full_tree, reduced_tree):
    """Numbers files hold only \\newcommand and \\newif lines, each value a number or a label of
    at most three words; tables hold no sentence (a full stop before a capital or a line end)."""
    label = re.compile(r"(?:\b[A-Za-z']{2,}\b[ ,;:]*){%d,}" % (LABEL_WORDS + 1))
    for tree in (full_tree, reduced_tree):
        numbers = _generated_numbers(tree)
        for text in numbers:
            for line in text.splitlines():
                assert line.startswith(("\\newcommand{", "\\newif\\if", "%")), line
            for name, value in report.parse_macros(text).items():
                assert name in BANNERS or not label.search(_words(value)), (name, value)
        tables = [path for path in [*tree["tex"].values(), *tree["beyond"]["tex"].values()]
                  if path.read_text() not in numbers]
        assert len(tables) == 11
        for path in tables:
            sentences = re.findall(r"[a-z]{2}[.!?](?:\s+[A-Z]|\s*$)", _words(path.read_text()),
                                   flags=re.M)
            assert not sentences, (path.name, sentences)


def test_formatting_helpers():
    assert report.tex_number(-0.0004, 3) == "0.000"
    assert report.tex_number(-0.25, 2) == r"\ensuremath{-0.25}"
    assert report.tex_number(float("nan"), 2) == "n/a"
    assert report.fmt_sci(7.3e-12) == r"\ensuremath{7.3\times10^{-12}}"
    assert report.fmt_sci(1e-6) == r"\ensuremath{10^{-6}}"
    assert report.number_words(75) == "SeventyFive"
    assert report.number_words(100) == "OneHundred"
    assert report.format_best_params({"model__alpha": 0.01}) == r"$\alpha{=}0.01$"
    assert report.format_best_params({"max_depth": None, "n_estimators": 300}) == \
        r"$n{=}300$, depth${=}\infty$"
    assert report.feature_set("['y_m', 'ay_early_m_s2']") == {"y_m", "ay_early_m_s2"}
    assert report.feature_set("y_m;vy_m_s") == {"y_m", "vy_m_s"}
    with pytest.raises(ValueError):
        report.Macros().add("Bad1", "x")


def test_tex_inputs_of_a_small_campaign(reduced_tree):
    macros = _macros(reduced_tree)
    metrics = json.loads((reduced_tree["root"] / "models" / "window_050ms" / "metrics.json")
                         .read_text())
    assert macros["NTest"] == str(metrics["n_test"]) and metrics["n_test"] <= 2
    assert "SweepRidgeTestRsqThirty" in macros and "SweepRidgeTestRsqFirst" in macros


# ------------------------------------------------------------------------ beyond the paper

BEYOND_FIGURES = [spec.name for spec in figure_table.FIGURES if spec.section == "assessment"]


@pytest.mark.parametrize("name", BEYOND_FIGURES)
def test_every_beyond_figure_is_written(full_tree, reduced_tree, name):
    for tree in (full_tree, reduced_tree):
        pdf, png = tree["beyond"]["figures"][name]
        assert pdf.read_bytes()[:5] == b"%PDF-" and pdf.stat().st_size > 8_000
        width, height = _png_size(png)
        assert width > 350 and height > 200


def test_beyond_numbers_equal_the_artifacts(full_tree):
    macros = report.parse_macros(full_tree["beyond"]["tex"]["beyond_numbers"].read_text())
    paths = full_tree["beyond"]["paths"]
    comparison = pd.read_csv(paths["comparison"]).set_index(["model", "split"])
    assert macros["KDTestRsq"] == report.fmt_r2(comparison.loc[("kd", "test"), "r2"])
    assert macros["KDTestRMSEMm"] == report.fmt_mm(comparison.loc[("kd", "test"), "rmse_m"])
    boot = pd.read_csv(paths["bootstrap"]).set_index(["model", "metric"])
    assert macros["BootForestRsqLow"] == report.fmt_r2(boot.loc[("random_forest", "r2"), "low"])
    assert macros["BootDiffForestRidgeRsqHigh"] == report.fmt_r2(
        boot.loc[("random_forest-ridge", "r2"), "high"])
    kfold = pd.read_csv(paths["kfold"]).set_index(["model", "metric"])
    assert macros["FoldKDRsqMean"] == report.fmt_r2(kfold.loc[("kd", "r2"), "mean"])
    extra = pd.read_csv(paths["extrapolation"]).set_index(["scenario", "model"])
    assert macros["ExtraLowHighForestRMSEMm"] == report.fmt_mm(
        extra.loc[("low_to_high", "random_forest"), "rmse_m"])
    noise = json.loads(paths["noise"].read_text())
    assert macros["NoiseRsqMax"] == report.fmt_r2(noise["dataset"]["r2_max"])
    assert macros["NoiseRMSEFloorMm"] == report.fmt_mm(noise["dataset"]["rmse_floor_m"])
    fit = json.loads(paths["fit"].read_text())
    assert macros["KDEll"] == report.tex_number(fit["ell_m_s2"], 2)
    # No clash with the reproduction's macros.
    assert not set(macros) & set(_macros(full_tree))


def test_independent_beds_numbers_equal_the_artifacts(full_tree, reduced_tree):
    tex = full_tree["beyond"]["tex"]
    macros = report.parse_macros(tex["beyond_beds_numbers"].read_text())
    paths = full_tree["beyond"]["paths"]
    summary = json.loads(paths["beds_summary"].read_text())
    scores = pd.read_csv(paths["beds_scores"]).set_index(["campaign", "model", "metric"])
    boot = pd.read_csv(paths["beds_bootstrap"]).set_index(["campaign", "model", "metric"])
    assert macros["BedsN"] == str(summary["n_pairs"]) == "30"
    assert macros["BedsDiffSdMm"] == report.fmt_mm(summary["difference_sd_m"])
    assert macros["BedsBedSdMm"] == report.fmt_mm(summary["bed_sd_m"])
    assert macros["BedsRidgeRTwoShared"] == report.fmt_r2(scores.loc[("shared", "ridge", "r2"), "mean"])
    assert macros["BedsRandomForestMAEMmDiffHigh"] == report.fmt_mm(
        scores.loc[("independent-shared", "random_forest", "mae_m"), "high"])
    assert macros["BedsRandomForestRTwoDiffBootLow"] == report.fmt_r2(boot.loc[("independent", "random_forest", "r2"), "low"])
    assert macros["BedsRidgeMAEMmSurfaceDiffBootHigh"] == report.fmt_mm(boot.loc[("surface", "ridge", "mae_m"), "high"])
    assert macros["BedsRidgeRTwoSurface"] == report.fmt_r2(scores.loc[("surface", "ridge", "r2"), "mean"])
    table = tex["beyond_beds_table"].read_text()
    assert report.fmt_r2(scores.loc[("independent", "random_forest", "r2"), "mean"]) in table
    assert table.count("\\\\") == 2 + 4  # two header rows, two models x two metrics
    assert tex["beyond_beds_ranking"].read_text().count("\\Feat") == 6
    assert not set(macros) & (set(_macros(full_tree)) | set(report.parse_macros(tex["beyond_numbers"].read_text())))
    reduced = reduced_tree["beyond"]["tex"]
    assert "not available" in reduced["beyond_beds_table"].read_text()
    assert set(report.parse_macros(reduced["beyond_beds_numbers"].read_text())) == set(macros)
    flags = report.parse_flags(tex["beyond_beds_numbers"].read_text())
    reduced_flags = report.parse_flags(reduced["beyond_beds_numbers"].read_text())
    assert set(reduced_flags) == set(flags) == set(beds_report.BEDS_FLAGS)
    assert flags["BedsAvailable"] and not any(reduced_flags.values())


def test_beyond_tables_use_defined_macros(full_tree, reduced_tree):
    for tree in (full_tree, reduced_tree):
        defined = {name for text in _generated_numbers(tree) for name in report.parse_macros(text)}
        for name in ("beyond_beds_table", "beyond_beds_ranking"):
            text = tree["beyond"]["tex"][name].read_text()
            used = set(re.findall(r"\\([A-Z][A-Za-z]+)", text))
            assert used <= defined, (name, used - defined)
    reduced_flags = report.parse_flags(reduced_tree["beyond"]["tex"]["beyond_numbers"].read_text())
    assert not reduced_flags["NoiseAvailable"]
    assert report.parse_flags(full_tree["beyond"]["tex"]["beyond_numbers"].read_text())["NoiseAvailable"]
    assert "not available" in reduced_tree["beyond"]["tex"]["beyond_table_models"].read_text()


# ------------------------------------------------------------------------------ decisions

def test_flags_render_and_parse_back():
    m = report.Macros()
    m.add("NTest", "20")
    m.flag("ForestWins", True)
    m.update_flags(report.choice("Leader", "Tie", ("Forest", "Tie", "Ridge")))
    text = m.render()
    assert "\\newif\\ifForestWins\\ForestWinstrue" in text.splitlines()
    assert report.parse_flags(text) == {"ForestWins": True, "LeaderForest": False,
                                        "LeaderTie": True, "LeaderRidge": False}
    assert report.parse_macros(text) == {"NTest": "20"}
    with pytest.raises(ValueError):
        m.flag("NTest", False)  # a flag may not share its name with a macro
    with pytest.raises(ValueError):
        report.choice("Leader", "Nobody", ("Forest", "Ridge"))


def _leader(flags: dict) -> str:
    chosen = [name for name in report.LEADERS if flags[f"TestLeader{name}"]]
    assert len(chosen) == 1, chosen
    return chosen[0]


def test_difference_decisions_follow_the_test_scores(full_tree):
    data = _load_report_data(full_tree["root"], full_tree["config"])
    scores = data.metrics["models"]
    paper = report.PAPER["models"]
    scores["random_forest"]["test_r2"], scores["ridge"]["test_r2"] = 0.97, 0.88
    flags = report.difference_decisions(data)
    assert _leader(flags) == "Forest"
    assert flags["ForestTestAbovePaper"] and not flags["RidgeTestAbovePaper"]
    assert not flags["TestShiftSameWay"]
    assert "\\newif\\ifTestLeaderForest\\TestLeaderForesttrue" in report.build_macros(data).render()
    scores["ridge"]["test_r2"] = 0.99
    assert _leader(report.difference_decisions(data)) == "Ridge"
    scores["ridge"]["test_r2"] = 0.97 + report.TIE_R2 / 2
    assert _leader(report.difference_decisions(data)) == "Tie"
    # Close to the paper on both: a small shift, whatever the CV spread.
    scores["ridge"]["test_r2"] = paper["ridge"]["test_r2"] + 0.01
    scores["random_forest"]["test_r2"] = paper["random_forest"]["test_r2"] - 0.02
    flags = report.difference_decisions(data)
    assert flags["TestShiftKnown"] and flags["TestShiftSmall"]
    scores["ridge"]["test_r2"] = float("nan")
    flags = report.difference_decisions(data)
    assert _leader(flags) == "Undefined" and not flags["TestShiftKnown"]


def test_difference_decisions_follow_the_data(full_tree):
    data = _load_report_data(full_tree["root"], full_tree["config"])
    forest = data.metrics["models"]["random_forest"]
    for fraction, expected in ((0.9, "More"), (0.7, "Same"), (0.5, "Fewer")):
        forest["fraction_within_10pct"] = fraction
        flags = report.difference_decisions(data)
        assert [o for o in report.BAND_COMPARISONS if flags[f"ForestBandVsPaper{o}"]] == [expected]
    contact = data.drops["contact_time_geometric_s"]
    data.drops["contact_time_geometric_s"] = report.PAPER["contact_time_mean_s"] + 0 * contact
    assert report.difference_decisions(data)["ContactAgrees"]
    data.drops["contact_time_geometric_s"] = report.PAPER["contact_time_mean_s"] - 0.005 + 0 * contact
    flags = report.difference_decisions(data)
    assert not flags["ContactAgrees"] and not flags["ContactLater"]
    assert not flags["AnyExcluded"] or int((~data.drops["included"]).sum()) > 0
    data.drops["included"] = [False] + [True] * (len(data.drops) - 1)
    flags = report.difference_decisions(data)
    assert flags["AnyExcluded"] and flags["OneExcluded"]


def _set(frame: pd.DataFrame, where: dict, **values) -> None:
    rows = np.logical_and.reduce([frame[column] == value for column, value in where.items()])
    assert rows.sum() == 1, where
    for column, value in values.items():
        frame.loc[rows, column] = value


def test_conclusion_decisions_follow_the_folds(full_tree):
    data = _load_beyond_data(full_tree["root"], full_tree["config"], full_tree["beyond"]["paths"])
    for model, r2 in (("ridge", 0.95), ("random_forest", 0.97), ("kd", 0.975)):
        _set(data.kfold, {"model": model, "metric": "r2"}, mean=r2)
    _set(data.bootstrap, {"model": "random_forest-ridge", "metric": "r2"}, low=0.005, high=0.04)
    flags = beyond_report.conclusion_decisions(data)
    assert flags["FoldBothReachClaim"] and flags["FoldForestAboveRidge"]
    assert flags["BootForestRidgeSignificant"]
    assert flags["KDVersusForestMatches"] and flags["KDAboveRidge"]
    _set(data.bootstrap, {"model": "random_forest-ridge", "metric": "r2"}, low=-0.005)
    _set(data.kfold, {"model": "ridge", "metric": "r2"}, mean=0.85)
    _set(data.kfold, {"model": "kd", "metric": "r2"}, mean=0.99)
    flags = beyond_report.conclusion_decisions(data)
    assert not flags["FoldBothReachClaim"] and not flags["BootForestRidgeSignificant"]
    assert flags["KDVersusForestAbove"] and not flags["KDVersusForestMatches"]
    _set(data.kfold, {"model": "kd", "metric": "r2"}, mean=0.80)
    flags = beyond_report.conclusion_decisions(data)
    assert flags["KDVersusForestBelow"] and not flags["KDAboveRidge"]


def test_noise_decisions_with_and_without_replicates(full_tree, reduced_tree):
    full = _load_beyond_data(full_tree["root"], full_tree["config"], full_tree["beyond"]["paths"])
    assert beyond_report.noise_decisions(full)["NoiseAvailable"]
    full.noise["within_density_r_with_label"] = {c: 0.1 for c in full.noise["within_density_r_with_label"]}
    assert not beyond_report.noise_decisions(full)["NoiseFeaturesFollowLabel"]
    full.noise["within_density_r_with_label"]["vx_m_s"] = -0.7
    assert beyond_report.noise_decisions(full)["NoiseFeaturesFollowLabel"]
    reduced = _load_beyond_data(reduced_tree["root"], reduced_tree["config"],
                                reduced_tree["beyond"]["paths"])
    flags = {**beyond_report.noise_decisions(reduced), **beyond_report.floor_decisions(reduced)}
    assert not any(flags.values()), flags


def test_beds_decisions_follow_the_twins(full_tree):
    summary, scores, bootstrap, ranking = _load_beds(full_tree["beyond"]["paths"])
    for model, high in (("ridge", 0.02), ("random_forest", -0.01)):
        _set(bootstrap, {"campaign": "independent", "model": model, "metric": "r2"}, high=high)
    flags = beds_report.beds_decisions(summary, scores, bootstrap, ranking)
    assert flags["BedsRandomForestLower"] and not flags["BedsRidgeLower"]
    assert flags["BedsLossSignificant"]
    _set(bootstrap, {"campaign": "independent", "model": "random_forest", "metric": "r2"}, high=0.01)
    assert not beds_report.beds_decisions(summary, scores, bootstrap, ranking)["BedsLossSignificant"]
    se = summary["difference_mean_se_m"]
    for mean, shifted, deeper in ((0.5 * se, False, True), (5 * se, True, True),
                                  (-5 * se, True, False)):
        flags = beds_report.beds_decisions({**summary, "difference_mean_m": mean}, scores,
                                           bootstrap, ranking)
        assert (flags["BedsShifted"], flags["BedsDeeper"]) == (shifted, deeper)


# ---------------------------------------------------------------------------------- LaTeX

def _build_report(root: Path, templates: Path = REPORT_SOURCE.parent) -> Path:
    """The commands of the `report` rule (workflow/rules/report.smk); templates: report/."""
    build_dir = root / "report"
    run_adapter("tex_figures", output={"tex": build_dir / "generated" / "figures.tex"},
                log={"log": root / "logs" / "figures" / "tex_figures.log"})
    # No study trees in the toy tree: the studies' part of the report is empty.
    run_adapter("tex_studies", output={"tex": build_dir / "generated" / "studies.tex"},
                log={"log": root / "logs" / "figures" / "tex_studies.log"}, params={"studies": [], "tree": "../studies"})
    run_adapter("tex_release", output={"tex": build_dir / "generated" / "release.tex"},
                log={"log": root / "logs" / "figures" / "tex_release.log"}, params={"version": VERSION})
    shutil.copy(templates / "report.tex", build_dir / "report.tex")
    log = build_dir / "latexmk.log"
    with open(log, "w") as stream:
        result = subprocess.run(
            ["latexmk", "-cd", "-g", "-pdf", "-interaction=nonstopmode", "-halt-on-error",
             "-outdir=build", str(build_dir / "report.tex")],
            stdout=stream, stderr=subprocess.STDOUT, timeout=240,
            env={**os.environ, "TEXINPUTS": f".:{templates}:"})
    assert result.returncode == 0, log.read_text()[-3000:]
    return build_dir / "build" / "report.pdf"


@pytest.mark.skipif(shutil.which("latexmk") is None or shutil.which("pdftotext") is None,
                    reason="latexmk or pdftotext not installed")
def test_report_pdf_quotes_the_metrics(full_tree):
    pdf = _build_report(full_tree["root"])
    text = subprocess.run(["pdftotext", "-layout", str(pdf), "-"], capture_output=True,
                          text=True, check=True).stdout
    window_ms = round(full_tree["config"]["features"]["main_window_s"] * 1000)
    metrics = json.loads((full_tree["root"] / "models" / f"window_{window_ms:03d}ms"
                          / "metrics.json").read_text())
    for scores in metrics["models"].values():
        assert f"{scores['test_r2']:.3f}" in text
    assert f"Version {VERSION} of the workflow" in text
    assert "??" not in text, "undefined reference in the report"
    log = (full_tree["root"] / "report" / "build" / "report.log").read_text()
    assert "undefined" not in log.lower()
    # The prose follows the flags: the sentence of the branch taken, not of the others.
    flags = report.parse_flags(full_tree["tex"]["numbers"].read_text())
    words = " ".join(text.split())
    leader = {"Forest": "As in the paper, Random Forest scores higher than Ridge",
              "Tie": "Random Forest and Ridge score alike",
              "Ridge": "Unlike the paper, Ridge scores higher than Random Forest",
              "Undefined": "the test R2 is undefined"}
    for name, sentence in leader.items():
        assert (sentence in words) == flags[f"TestLeader{name}"], name


@pytest.mark.skipif(shutil.which("latexmk") is None or shutil.which("pdftotext") is None,
                    reason="latexmk or pdftotext not installed")
def test_report_pdf_of_a_small_campaign_says_what_is_missing(reduced_tree):
    """No replicate drops and no independent beds: the branches for missing data are taken."""
    pdf = _build_report(reduced_tree["root"])
    text = subprocess.run(["pdftotext", str(pdf), "-"], capture_output=True, text=True,
                          check=True).stdout
    words = " ".join(text.replace("-\n", "").split())
    assert "are not available to this run" in words
    assert "Without replicate drops the noise floor is not available" in words
    assert "has not been run for these results" in words
    assert "The paper drops every intruder onto the same bed" not in words
    log = (reduced_tree["root"] / "report" / "build" / "report.log").read_text()
    assert "undefined" not in log.lower()


def test_cost_appendix_equals_the_benchmarks(full_tree):
    """The cost macros and table come from the benchmark files and stop records."""
    root = full_tree["root"]
    text = full_tree["tex"]["costs"].read_text()
    macros = report.parse_macros(text)
    walls = [costs.read_benchmark(p)["job_wall_time_s"]
             for p in sorted((root / "benchmarks" / "drops").glob("rho_*.tsv"))]
    assert macros["CostDrops"] == str(len(walls))
    assert macros["CostDropMeanS"] == f"{np.mean(walls):.0f}"
    assert macros["CostDropMaxS"] == f"{max(walls):.0f}"
    settle = costs.read_benchmark(root / "benchmarks" / "bed" / "settle.tsv")["job_wall_time_s"]
    assert macros["CostSerialH"] == f"{(settle + sum(walls)) / 3600:.2f}"
    table, _ = _costs(root, full_tree["config"])
    groups = costs.by_stop_time(table)
    assert groups["drops"].sum() == len(walls)
    for row in groups.itertuples():  # one table line per stop time, with its drop count
        assert f"\n{row.physical_time_s * 1e3:.0f} & {row.drops} &" in text


def _draw_toy_figure(inputs, params):
    """A figure the table knows only through its entry: d_pen against rho."""
    drops = read_drops(inputs["drops"])
    fig = plotting.new_figure(plotting.SINGLE_WIDTH_IN, 2.5)
    fig.add_subplot().plot(drops["density_kg_m3"], drops["penetration_depth_m"] * 1e3, "o")
    return fig, f"toy figure of {len(drops)} drops"


@pytest.mark.skipif(shutil.which("latexmk") is None or shutil.which("pdftotext") is None,
                    reason="latexmk or pdftotext not installed")
def test_a_figure_added_to_the_table_alone_is_built_and_in_the_report(full_tree, tmp_path):
    toy = figure_table.FigureSpec("toy_depth_vs_density", _draw_toy_figure,
                                  {"drops": "dataset/drops.csv"}, section="results")
    templates = tmp_path / "report"
    shutil.copytree(REPORT_SOURCE.parent, templates)
    # Its caption template: the one file beside the entry (report/figures/<name>.tex).
    (templates / "figures" / "toy_depth_vs_density.tex").write_text(
        "\\begin{figure}[htbp]\\centering\\includegraphics[width=0.5\\linewidth]{toy_depth_vs_density.pdf}\n"
        "\\caption{Toy figure added through the figure table.}\\label{fig:toy}\\end{figure}\n")
    figure_table.register_figure(toy)
    try:
        drawn = _draw_figures(full_tree["root"], full_tree["config"], ("results",))
        pdf = _build_report(full_tree["root"], templates)
    finally:
        figure_table.unregister_figure(toy.name)
    assert drawn["toy_depth_vs_density"][0].read_bytes()[:5] == b"%PDF-"
    text = subprocess.run(["pdftotext", str(pdf), "-"], capture_output=True, text=True, check=True).stdout
    assert "Toy figure added through the figure table." in text
    # Placed in its section (Results): after that heading, before the next section's.
    results = re.search(r"^\d+\s+Results$", text, re.M).start()
    comparison = re.search(r"^\d+\s+Comparison with the paper$", text, re.M).start()
    assert results < text.index("Toy figure added") < comparison
