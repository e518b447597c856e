"""The figure table: one entry per figure, from which the figure rules, the report's figure
list and the tests are all made.

An entry names the figure (figures/<name>.pdf and .png, rule figure_<name>), the function that
draws it (figure_drawing.py), the artifacts it reads, the settings it uses, its caption (a TeX
template under report/ holding the whole float) and the report section it belongs to. A figure
added here is built by `snakemake` and placed in the report: where report.tex places it with
\\ReportFigure{<name>}, or else at the end of its section.

Input paths are relative to the results folder, with placeholders that figures.smk fills in:
{main_models} (models/window_<ms>ms of the main window), {schematic_drop} and {schematic_key}
(the drop the schematic draws), {network_light} and {network_heavy} (the force network's
lightest and heaviest drops), {density_key} (expanded to every campaign drop: a list),
{ensemble_members} (the replicate drops' table, config beyond.noise_floor.members_csv).
A path starting with "?" is optional: the input is given only when the file exists.

This module imports no plotting library, so that parsing the workflow stays light.
"""
from __future__ import annotations

import importlib
import os
from dataclasses import dataclass
from typing import Callable, Sequence

from penetration.simulation.campaign import pick_density_key
from penetration.simulation.engines import engine as engine_of

# Settings a drawing function may ask for; figures.smk takes each from the config.
FIGURE_PARAMS = ("window_s", "early_fraction", "late_fraction", "snapshot_time_s",
                 "noise_floor_setting")
SECTIONS = {"results": "Figures", "assessment": "Beyond the paper", "appendix": "Figures"}
DRAWING_MODULE = "penetration.publish.figure_drawing"


@dataclass(frozen=True)
class FigureSpec:
    name: str
    draw: str | Callable            # function name in figure_drawing.py, "module:function", or a callable
    inputs: dict[str, str]
    params: tuple[str, ...] = ()
    section: str = "results"        # key of SECTIONS: where in the report, and the HTML report's category
    caption: str = ""               # TeX template under report/; default figures/<name>.tex
    rst_caption: str = ""           # caption of `snakemake --report`; default captions/<name>.rst
    # The engines whose campaigns draw it (simulation.engine): the force network needs LIGGGHTS's
    # visual dump.
    engines: tuple[str, ...] = ("liggghts", "lammps")

    @property
    def caption_template(self) -> str:
        return self.caption or f"figures/{self.name}.tex"

    @property
    def rst_caption_file(self) -> str:
        return self.rst_caption or f"captions/{self.name}.rst"

    def _module_and_function(self) -> tuple[str, str]:
        module, _, function = self.draw.rpartition(":")
        return module or DRAWING_MODULE, function

    def drawing_function(self) -> Callable:
        if callable(self.draw):
            return self.draw
        module, function = self._module_and_function()
        return getattr(importlib.import_module(module), function)

    def drawing_module(self) -> str:
        """The module that holds the drawing function (its code is the figure rule's input)."""
        return self.draw.__module__ if callable(self.draw) else self._module_and_function()[0]


WINDOW = ("window_s", "early_fraction", "late_fraction")
DATASET = {"drops": "dataset/drops.csv", "features": "dataset/features.csv"}

# In the report's order.
FIGURES: list[FigureSpec] = [
    FigureSpec("trajectories", "trajectories",
               {"trajectories": "trajectories/rho_{density_key}.csv.gz", "drops": "dataset/drops.csv",
                "bed": "bed/bed.json"}, params=("window_s",)),
    FigureSpec("schematic", "schematic",
               {"bed": "bed/bed.json", "snapshot_50ms": "{schematic_drop}/snapshot_050ms.csv",
                "snapshot_final": "{schematic_drop}/snapshot_final.csv", "stop": "{schematic_drop}/stop.json",
                "trajectory": "trajectories/rho_{schematic_key}.csv.gz"}, params=("snapshot_time_s",)),
    FigureSpec("correlation", "correlation", DATASET, params=WINDOW),
    FigureSpec("features_vs_penetration", "features_vs_penetration", DATASET, params=WINDOW),
    FigureSpec("distributions", "distributions", DATASET, params=WINDOW),
    FigureSpec("predicted_vs_real", "predicted_vs_real",
               {"predictions": "{main_models}/predictions.csv", "metrics": "{main_models}/metrics.json"}),
    FigureSpec("residuals", "residuals", {"predictions": "{main_models}/predictions.csv"}),
    FigureSpec("window_sweep", "window_sweep",
               {"sweep": "models/sweep.csv", "drops": "dataset/drops.csv"}, params=("window_s",)),
    FigureSpec("kd_baseline", "kd_baseline",
               {"predictions": "beyond/kd/predictions.csv", "fit": "beyond/kd/fit.json",
                "comparison": "beyond/kd/comparison.csv", **DATASET,
                "trajectories": "trajectories/rho_{density_key}.csv.gz"},
               params=("window_s",), section="assessment"),
    FigureSpec("extrapolation", "extrapolation",
               {"predictions": "beyond/extrapolation/predictions.csv",
                "metrics": "beyond/extrapolation/metrics.csv",
                "details": "beyond/extrapolation/details.json", "drops": "dataset/drops.csv"},
               section="assessment"),
    FigureSpec("uncertainty", "uncertainty",
               {"bootstrap": "beyond/uncertainty/bootstrap.csv", "folds": "beyond/uncertainty/kfold_folds.csv",
                "kfold": "beyond/uncertainty/kfold_summary.csv",
                "curve": "beyond/uncertainty/learning_curve_summary.csv",
                "noise": "beyond/noise_floor/noise_floor.json"}, section="assessment"),
    FigureSpec("noise_floor", "noise_floor_drawing",
               {"members": "?{ensemble_members}", "noise": "beyond/noise_floor/noise_floor.json",
                "statistics": "beyond/noise_floor/statistics.csv",
                "bootstrap": "beyond/uncertainty/bootstrap.csv",
                "kfold": "beyond/uncertainty/kfold_summary.csv", "drops": "dataset/drops.csv"},
               params=("noise_floor_setting",), section="assessment"),
    FigureSpec("independent_beds", "independent_beds",
               {"summary": "beyond/independent_beds/summary.json",
                "paired": "beyond/independent_beds/paired.csv",
                "scores": "beyond/independent_beds/scores.csv"}, section="assessment"),
    FigureSpec("prediction_intervals", "penetration.publish.interval_figures:prediction_intervals",
               {"intervals": "prediction_intervals/intervals.csv.gz", "coverage": "prediction_intervals/coverage.csv",
                "summary": "prediction_intervals/summary.json", "noise_statistics": "beyond/noise_floor/statistics.csv"},
               section="assessment"),
    FigureSpec("force_chains", "penetration.publish.force_chain_figures:force_chains",
               {"summary": "force_network/summary.json", "drops": "force_network/drops.csv", "bed": "bed/bed.json",
                "light_instants": "{network_light}/instants.csv.gz", "heavy_instants": "{network_heavy}/instants.csv.gz",
                "light_statistics": "{network_light}/statistics.csv",
                "heavy_statistics": "{network_heavy}/statistics.csv"}, section="assessment",
               engines=("liggghts",)),
    FigureSpec("drop_costs", "drop_costs", {"table": "benchmarks/drop_costs.csv"}, section="appendix"),
]


def placeholders(config: dict, density_keys: Sequence[str]) -> dict[str, str]:
    """Values of the input paths' placeholders for a campaign (see the module's docstring)."""
    schematic_key = pick_density_key(density_keys, config["figures"].get("schematic_density", "max"))
    return {
        "main_models": f"models/window_{round(config['features']['main_window_s'] * 1000):03d}ms",
        "schematic_drop": f"drops/rho_{schematic_key}",
        "schematic_key": schematic_key,
        "ensemble_members": config["beyond"]["noise_floor"]["members_csv"] or "",
        "density_key": "{density_key}",
        # The force-chain figure's two drops: the campaign's lightest and heaviest.
        "network_light": f"force_network/rho_{pick_density_key(density_keys, 'min')}",
        "network_heavy": f"force_network/rho_{pick_density_key(density_keys, 'max')}",
    }


def settings(config: dict, names: Sequence[str] = FIGURE_PARAMS) -> dict:
    """The value of each named setting (of FIGURE_PARAMS) in a config."""
    where = {
        "window_s": ("features", "main_window_s"),
        "early_fraction": ("features", "early_subwindow_fraction"),
        "late_fraction": ("features", "late_subwindow_fraction"),
        "snapshot_time_s": ("drop", "snapshot_time_s"),
        "noise_floor_setting": ("beyond", "noise_floor", "reference_setting"),
    }
    values = {}
    for name in names:
        value = config
        for key in where[name]:
            value = value[key]
        values[name] = value
    return values


def resolve_inputs(spec: FigureSpec, results: str, values: dict[str, str],
                   density_keys: Sequence[str]) -> dict[str, str | list[str]]:
    """The entry's inputs as paths under `results`: {density_key} gives one path per drop, and
    an optional ("?") input is given only when its file exists now."""
    inputs: dict[str, str | list[str]] = {}
    for name, template in spec.inputs.items():
        optional = template.startswith("?")
        relative = template.lstrip("?").format_map(values)
        if "{density_key}" in relative:
            inputs[name] = [f"{results}/{relative}".format(density_key=key) for key in density_keys]
        elif not optional:
            inputs[name] = f"{results}/{relative}"
        elif relative and os.path.exists(f"{results}/{relative}"):
            inputs[name] = f"{results}/{relative}"
    return inputs


def figures_of(config: dict) -> list[FigureSpec]:
    """The entries a campaign of this config draws (by its simulation.engine)."""
    return [spec for spec in FIGURES if engine_of(config) in spec.engines]


def figure(name: str) -> FigureSpec:
    for spec in FIGURES:
        if spec.name == name:
            return spec
    raise KeyError(f"no figure '{name}' in the figure table ({', '.join(s.name for s in FIGURES)})")


def register_figure(spec: FigureSpec) -> None:
    """Add an entry (in place: every reader of FIGURES sees it); tests add toy figures so."""
    if any(existing.name == spec.name for existing in FIGURES):
        raise ValueError(f"figure '{spec.name}' is already in the figure table")
    if spec.section not in SECTIONS or not set(spec.params) <= set(FIGURE_PARAMS):
        raise ValueError(f"figure '{spec.name}': section must be one of {sorted(SECTIONS)}, "
                         f"params among {FIGURE_PARAMS}")
    FIGURES.append(spec)


def unregister_figure(name: str) -> None:
    FIGURES.remove(figure(name))


def figure_list_tex(figures: list[FigureSpec] = FIGURES) -> str:
    """generated/figures.tex: the names of each report section's figures, in table order
    (report/figure_placement.tex places them)."""
    lines = ["% Generated from the figure table (penetration/publish/figure_table.py).\n"]
    for section in SECTIONS:
        names = ",".join(spec.name for spec in figures if spec.section == section)
        lines.append(f"\\newcommand{{\\FiguresOf{section}}}{{{names}}}\n")
    return "".join(lines)
