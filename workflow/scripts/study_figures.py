"""Snakemake adapter: a study's levels and cells figures, and its impact-scaling figure when it has that analysis."""
import pandas as pd

from penetration.learning import study_comparison
from penetration.publish import engine_figures, study_figures
from penetration.publish.paper_figures import save_figure
from penetration.runtime import logged, read_csv, read_json
from penetration.vocabulary import LEVEL_PREFIX, read_drops


def main(snakemake):
    with logged(snakemake.log[0]) as log:
        i, p = snakemake.input, snakemake.params
        features = p.settings["features"]
        floor = study_comparison.chaos_floor(read_json(i.noise_floor))
        fig = study_figures.levels_figure(read_csv(i.levels), p.factors, floor, features["main_window_s"],
                                          features["early_subwindow_fraction"], features["late_subwindow_fraction"],
                                          p.origin)
        save_figure(fig, snakemake.output.levels_pdf, snakemake.output.levels_png, p.dpi)
        log.info("levels figure: %d factors, %s windows", len(p.factors), p.origin)
        cells = read_csv(i.cells)
        fig = study_figures.cells_figure(cells, p.factors, p.density_label, features["main_window_s"],
                                         features["early_subwindow_fraction"], features["late_subwindow_fraction"],
                                         p.origin)
        save_figure(fig, snakemake.output.cells_pdf, snakemake.output.cells_png, p.dpi)
        log.info("cells figure: %d cells", cells["cell"].nunique())
        if "scaling_pdf" in snakemake.output.keys():
            drops = read_drops(i.drops)
            fig = study_figures.scaling_figure(drops[drops["included"]], f"{LEVEL_PREFIX}{p.gap_label}", read_json(i.fit),
                                               pd.read_csv(i.stopping), pd.read_csv(i.kd),
                                               read_json(i.campaign_kd) if "campaign_kd" in i.keys() else None)
            save_figure(fig, snakemake.output.scaling_pdf, snakemake.output.scaling_png, p.dpi)
            log.info("scaling figure: %d drops", int(drops["included"].sum()))
        if "engines_pdf" in snakemake.output.keys():
            engine_drops = pd.read_csv(i.engine_drops, dtype={"density_key": str})
            fig = engine_figures.engine_figure(engine_drops, pd.read_csv(i.engine_pairs),
                                               pd.read_csv(i.engine_predictions, dtype={"density_key": str}),
                                               features["main_window_s"], features["early_subwindow_fraction"],
                                               features["late_subwindow_fraction"])
            save_figure(fig, snakemake.output.engines_pdf, snakemake.output.engines_png, p.dpi)
            log.info("engines figure: %d drops", len(engine_drops))


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
