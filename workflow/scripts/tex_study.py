"""Snakemake adapter: the generated TeX of a study's report (penetration.publish.study_report)."""
import pandas as pd

from penetration.learning.study_comparison import chaos_floor
from penetration.publish import engine_report, study_report
from penetration.runtime import atomic_path, logged, read_csv, read_json
from penetration.vocabulary import read_drops


def write(path, text):
    with atomic_path(path) as out:
        out.write_text(text)


def main(snakemake):
    with logged(snakemake.log[0]) as log:
        i, p, o = snakemake.input, snakemake.params, snakemake.output
        summary, scores = read_json(i.summary), read_csv(i.scores)
        macros = study_report.study_macros(p.name, p.spec, summary, read_drops(i.drops), scores, p.window_s, p.confidence)
        twins = read_csv(i.twins)
        study_report.twin_macros(macros, twins, p.origin)
        has_twin_scores = "twin_scores" in i.keys()
        study_report.twin_score_macros(macros, read_csv(i.twin_scores) if has_twin_scores else None,
                                       read_csv(i.twin_bootstrap) if has_twin_scores else None, p.origin,
                                       p.uncertainty)
        cells, differences = read_csv(i.cells), read_csv(i.cell_differences)
        study_report.cell_macros(macros, cells, read_csv(i.pooled_spread), chaos_floor(read_json(i.noise_floor)), p.origin)
        macros.add("StudyCellsHead", study_report.cells_header(summary))
        macros.add("StudyCellsColumns", "l" * len(summary["factors"]) + "rrrrr")
        macros.flag("StudyHasCellDifferences", not differences.empty)
        write(o.numbers, macros.render())
        features = p.features
        write(o.table_twins, study_report.twins_table(twins, p.origin, p.window_s, features["early_subwindow_fraction"],
                                                      features["late_subwindow_fraction"]))
        levels = read_csv(i.levels)
        write(o.table_levels, study_report.levels_table(levels, summary, p.origin,
                                                                 p.spec.get("twins", {}).get("factors", [])))
        write(o.table_scores, study_report.scores_table(scores, summary))
        write(o.table_cells, study_report.cells_table(cells, summary, p.origin))
        write(o.table_cell_differences, study_report.cell_differences_table(
            differences, summary, p.origin, p.window_s, features["early_subwindow_fraction"],
            features["late_subwindow_fraction"]))
        if "impact_numbers" in o.keys():
            fit, kd = read_json(i.fit), pd.read_csv(i.kd)
            exponents, stopping = pd.read_csv(i.exponents), pd.read_csv(i.stopping)
            write(o.impact_numbers, study_report.impact_macros(fit, exponents, stopping, kd, read_json(i.campaign_kd)).render())
            write(o.table_exponents, study_report.exponents_table(exponents))
            write(o.table_stopping, study_report.stopping_table(stopping, kd))
        if "engine_numbers" in o.keys():
            quantities = study_report.cell_quantities(p.window_s, p.features["early_subwindow_fraction"],
                                                      p.features["late_subwindow_fraction"])
            pairs, costs = read_csv(i.engine_pairs), read_csv(i.engine_costs)
            write(o.engine_numbers, engine_report.engine_macros(read_json(i.engine_summary), pairs, read_csv(i.engine_transfer),
                                                                read_csv(i.engine_bootstrap), costs, quantities).render())
            write(o.engine_table_pairs, engine_report.pairs_table(pairs, quantities))
            write(o.engine_table_transfer, engine_report.transfer_table(read_csv(i.engine_transfer)))
            write(o.engine_table_costs, engine_report.costs_table(costs))
        log.info("study %s: %d macros, %d flags", p.name, len(macros.values), len(macros.flags))


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
