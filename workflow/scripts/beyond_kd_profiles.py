"""Snakemake adapter of rule kd_profiles: per-drop Katsuragi-Durian fits of the trajectories
after T_MAX, for every ell of the grid (penetration.kd.trajectory_profiles)."""

from penetration import dataset, evaluation, kd, models, trajectory
from penetration.runtime import atomic_path, logged, read_json

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    settings = snakemake.params.settings  # noqa: F821
    window_s = float(settings["features"]["main_window_s"])
    drops = models.read_drops(snakemake.input.drops)  # noqa: F821
    table = evaluation.campaign_table(drops, models.read_features(snakemake.input.features),  # noqa: F821
                                      window_s)
    paths = {dataset.density_key_of_path(p): p for p in snakemake.input.trajectories}  # noqa: F821
    keys = drops.set_index("drop_id").loc[table.index, "density_key"]
    trajectories = [trajectory.read(paths[key]) for key in keys]
    kcfg = settings["beyond"]["kd"]
    profiles = kd.trajectory_profiles(
        table.index, trajectories, table, read_json(snakemake.input.bed)["y_sup_m"],  # noqa: F821
        kd.Windows.from_config(settings["features"]), evaluation.ell_grid(kcfg),
        float(settings["drop"]["intruder_radius_m"]),
        float(settings["simulation"]["gravity_m_s2"]), float(kcfg["profile_step_s"]))
    with atomic_path(snakemake.output.profiles) as tmp:  # noqa: F821
        profiles.to_csv(tmp, index=False, float_format="%.10g")
    best = profiles.loc[profiles.groupby("drop_id")["trajectory_rmse_m"].idxmin()]
    log.info("%d drops x %d ell values; median best trajectory RMSE %.3f mm",
             len(table), profiles["ell_m_s2"].nunique(), best["trajectory_rmse_m"].median() * 1e3)
