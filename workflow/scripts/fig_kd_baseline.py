"""Snakemake adapter: the Katsuragi-Durian baseline beside Ridge and Random Forest (beyond 1)."""
import pandas as pd

from penetration import beyond_plots, dataset, evaluation, kd, models, plotting, trajectory
from penetration.runtime import logged, read_json

# Test drops drawn in panel (b): the lightest, the median and the densest.
N_EXAMPLES = 3

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    i = snakemake.input  # noqa: F821
    predictions = pd.read_csv(i.predictions)
    record = read_json(i.fit)
    fit = kd.fit_from_dict({k: record[k] for k in kd.KDFit.__dataclass_fields__})
    drops = models.read_drops(i.drops)
    table = evaluation.campaign_table(drops, models.read_features(i.features),
                                      float(snakemake.params.window_s))  # noqa: F821
    test = table.loc[record["test_ids"]].sort_values("density_kg_m3")
    picks = test.iloc[[0, len(test) // 2, len(test) - 1][:N_EXAMPLES]]
    paths = {dataset.density_key_of_path(p): p for p in i.trajectories}
    keys = drops.set_index("drop_id")["density_key"]
    examples = []
    for drop_id, row in picks.iterrows():
        traj = trajectory.read(paths[keys.loc[drop_id]])
        times, depths = kd.predicted_trajectory(fit, picks.loc[[drop_id]],
                                                float(traj["time_s"].iloc[-1]) - fit.windows.window_s)
        examples.append((float(row["density_kg_m3"]), traj, times, depths[0]))
    fig = beyond_plots.kd_baseline_figure(predictions, pd.read_csv(i.comparison), examples,
                                          fit.y_sup_m, fit.windows.window_s, record["post_hoc"])
    plotting.save_figure(fig, snakemake.output.pdf, snakemake.output.png,  # noqa: F821
                         snakemake.params.dpi)  # noqa: F821
    log.info("KD baseline figure, examples at %s kg/m^3",
             ", ".join(f"{d:.1f}" for d, *_ in examples))
