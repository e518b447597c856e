"""Snakemake adapter: the impact-scaling analysis of a drop-height study (penetration.learning.impact_scaling)."""
from penetration.analysis import study_dataset, trajectory
from penetration.learning import evaluation, impact_scaling, models
from penetration.learning import katsuragi_durian as kd
from penetration.runtime import logged, write_json
from penetration.vocabulary import LEVEL_PREFIX, read_drops, read_features


def main(snakemake):
    with logged(snakemake.log[0]) as log:
        p = snakemake.params
        config, uncertainty = p.settings, p.settings["beyond"]["uncertainty"]
        boot = dict(resamples=int(uncertainty["bootstrap_resamples"]), seed=int(uncertainty["seed"]),
                    confidence=float(uncertainty["confidence"]))
        radius = float(config["drop"]["intruder_radius_m"])
        grain_density = float(config["bed"]["grain_density_kg_m3"])
        gap_column = f"{LEVEL_PREFIX}{p.gap_label}"
        drops = read_drops(snakemake.input.drops)
        drops = drops[drops["included"]]
        # A drop whose intruder came near the bottom wall felt it, not only the bed.
        floor_limit = p.floor_clearance_diameters * 2 * radius
        free = drops[drops["floor_clearance_m"] >= floor_limit]
        # A lowest point that stayed above y_sup has no depth to take the log of.
        below = free[free["penetration_depth_m"] + radius > 0]
        fit = impact_scaling.scaling_fit(below, grain_density, radius, **boot)
        exponents = impact_scaling.group_exponents(below, gap_column, grain_density, radius, **boot)
        stopping = impact_scaling.stopping_times(below, gap_column, radius)
        window_s = float(config["features"]["main_window_s"])
        features = read_features(snakemake.input.features, window_s)
        features = features[features["window_origin"] == "reference_gap"].set_index("drop_id")
        by_id = dict(zip(range(len(snakemake.input.trajectories)), snakemake.input.trajectories))
        trajectories = {int(row.drop_id): study_dataset.shifted_trajectory(
            trajectory.read(by_id[int(row.drop_id)]), float(row.window_shift_s), float(config["simulation"]["output_interval_s"]))
            for row in free.itertuples()}
        kcfg = config["beyond"]["kd"]
        bed_constants = impact_scaling.kd_bed_constants(
            free, gap_column, features, trajectories, kd.Windows.from_config(config["features"]),
            evaluation.ell_grid(kcfg), radius, float(config["simulation"]["gravity_m_s2"]),
            float(kcfg["profile_step_s"]), **boot)
        write_json(snakemake.output.fit, fit | {
            "drops": int(len(drops)), "reached_floor": int(len(drops) - len(free)),
            "above_surface": int(len(free) - len(below)),
            "density_ratio_min": float(below["density_kg_m3"].min() / grain_density),
            "density_ratio_max": float(below["density_kg_m3"].max() / grain_density),
            "floor_clearance_limit_m": floor_limit, "grain_density_kg_m3": grain_density,
            "intruder_radius_m": radius, "law_stop_ratio": impact_scaling.AMBROSO_STOP_RATIO})
        for table, path in ((exponents, snakemake.output.exponents), (stopping, snakemake.output.stopping),
                            (bed_constants, snakemake.output.kd)):
            models.write_csv(path, table)
        log.info("d ~ (rho/rho_g)^%.3f H^%.3f over %d drops (%d reached the floor); KD ell by gap: %s",
                 fit["density_ratio_exponent"], fit["drop_distance_exponent"], fit["n"], len(drops) - len(free),
                 ", ".join(f"{r.gap_m:g}: {r.ell_m_s2:.3g}" for r in bed_constants.itertuples()))


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
