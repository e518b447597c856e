"""A realistic fake results tree, for developing and testing the figures and report stage.

It writes every artifact the figures and the report read (see the file list in `make_fake_results`)
with plausible physics, without LIGGGHTS:
- bed: a jittered triangular packing of polydisperse grains, surface y_sup = max(y + r);
- drop: the intruder starts 1 mm (config drop.gap_m) above the surface, falls freely until a
  contact time near 26 ms (the first grain it meets sits below the highest grain top), then is
  decelerated as a damped oscillator whose equilibrium depth grows with rho, with a step near
  rho = 36 kg/m^3 (the paper's second group of deep drops) and a random late perturbation
  (the chaotic sensitivity of real beds), so the label spans ~10-55 mm and is not a perfect
  function of the early window;
- models: real Ridge / Random Forest fits (fixed hyperparameters, small forests for speed) on the
  fake features, so predictions, metrics, importances, subsets and the window sweep agree.

Run as a script to write a tree for looking at the figures:
    .venv/bin/python tests/fake_results.py /tmp/fake_results [n_drops]
"""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from penetration.vocabulary import FEATURE_COLUMNS, FEATURES, MODEL_KEYS, read_drops, read_features

GRAVITY_M_S2 = 9.81
REPO = Path(__file__).resolve().parent.parent


def load_config(path: str | Path = REPO / "config.yaml") -> dict:
    with open(path) as stream:
        config = yaml.safe_load(stream)
    config["results_dir"] = None
    return config


# ----------------------------------------------------------------------------------------- bed

def fake_bed(config: dict, rng: np.random.Generator) -> pd.DataFrame:
    """Jittered triangular packing filling the box width, grain_count polydisperse grains."""
    bed = config["bed"]
    box_x, count = bed["box_x_m"], bed["grain_count"]
    d_mean, spread = bed["grain_diameter_mean_m"], bed["grain_diameter_relative_spread"]
    classes = np.linspace(1 - spread, 1 + spread, bed["size_classes"]) * d_mean / 2
    radius = rng.choice(classes, size=count)
    pitch = 1.04 * d_mean
    per_row = int(box_x / pitch)
    row_height = pitch * math.sqrt(3) / 2
    index = np.arange(count)
    row, column = index // per_row, index % per_row
    x = (column + 0.5 + 0.5 * (row % 2)) * pitch * (box_x / (pitch * (per_row + 0.5)))
    y = d_mean / 2 + row * row_height
    x = x + rng.normal(0, 0.06 * d_mean, count)
    y = y + rng.normal(0, 0.06 * d_mean, count)
    x = np.clip(x, radius, box_x - radius)
    return pd.DataFrame({"id": index + 1, "x_m": x, "y_m": y, "radius_m": radius})


def push_out_of_intruder(grains: pd.DataFrame, x_m: float, y_m: float, radius_m: float
                         ) -> pd.DataFrame:
    """Grains overlapping the intruder moved radially onto its rim (a crude crater)."""
    moved = grains.copy()
    dx, dy = moved["x_m"] - x_m, moved["y_m"] - y_m
    distance = np.hypot(dx, dy)
    reach = radius_m + moved["radius_m"]
    inside = distance < reach
    scale = reach[inside] / np.maximum(distance[inside], 1e-9)
    moved.loc[inside, "x_m"] = x_m + dx[inside] * scale
    moved.loc[inside, "y_m"] = y_m + dy[inside] * scale
    return moved


# ---------------------------------------------------------------------------------- trajectory

def equilibrium_depth_m(rho: np.ndarray, radius_m: float) -> np.ndarray:
    """Depth below the contact point at which the fake bed would hold the intruder."""
    scale = radius_m / 0.01
    smooth = 0.0185 + 0.00072 * (rho - 10.0)
    step = 0.012 / (1.0 + np.exp(-(rho - 36.0) / 1.2))
    return scale * (smooth + step)


def fake_trajectory(rho: float, x0_m: float, y0_m: float, t_contact_s: float, radius_m: float,
                    block_time_s: float, output_interval_s: float, stop_speed_m_s: float,
                    max_blocks: int, creep: bool, rng: np.random.Generator
                    ) -> tuple[pd.DataFrame, dict]:
    """Free fall, then a damped oscillator; runs in blocks until the block-mean speed is low."""
    s_eq = float(equilibrium_depth_m(np.array([rho]), radius_m)[0])
    omega = math.sqrt(GRAVITY_M_S2 / s_eq)
    zeta = 0.85
    omega_d = omega * math.sqrt(1 - zeta**2)
    v_contact = GRAVITY_M_S2 * t_contact_s
    amp_a = -s_eq
    amp_b = (v_contact + zeta * omega * amp_a) / omega_d
    late_shift_m = rng.normal(0.0, 0.0022) * (radius_m / 0.01)
    # The bed under the intruder is not symmetric: every drop drifts to the left, heavier ones
    # more (the paper's negative r of dx and vx with the label), with a long-tailed spread.
    lateral_accel = -(0.05 + 0.012 * (rho - 10.0)) * rng.lognormal(0.0, 0.5)

    rows_per_block = int(round(block_time_s / output_interval_s))
    blocks = 0
    while True:
        blocks += 1
        n_rows = blocks * rows_per_block + 1
        t = np.arange(n_rows) * output_interval_s
        tau = np.clip(t - t_contact_s, 0.0, None)
        decay = np.exp(-zeta * omega * tau)
        u = decay * (amp_a * np.cos(omega_d * tau) + amp_b * np.sin(omega_d * tau))
        du = decay * ((-zeta * omega * amp_a + omega_d * amp_b) * np.cos(omega_d * tau)
                      + (-zeta * omega * amp_b - omega_d * amp_a) * np.sin(omega_d * tau))
        depth = s_eq + u
        # Late random shift, switched on smoothly after ~60 ms (invisible in the early window).
        ramp_arg = np.clip((t - 0.06) / 0.12, 0.0, 1.0)
        ramp = ramp_arg**2 * (3 - 2 * ramp_arg)
        d_ramp = np.gradient(ramp, t)
        depth = depth + late_shift_m * ramp
        ddepth = du + late_shift_m * d_ramp
        if creep:
            depth = depth + 0.015 * np.clip(t - 0.1, 0, None)
            ddepth = ddepth + 0.015 * (t > 0.1)
        free = t < t_contact_s
        y = np.where(free, y0_m - 0.5 * GRAVITY_M_S2 * t**2,
                     y0_m - 0.5 * GRAVITY_M_S2 * t_contact_s**2 - depth)
        vy = np.where(free, -GRAVITY_M_S2 * t, -ddepth)
        vx = lateral_accel * tau * np.exp(-tau / 0.04)
        x = x0_m + lateral_accel * (0.04**2) * (1 - np.exp(-tau / 0.04) * (1 + tau / 0.04))
        omega_z = -vx / radius_m * 0.4
        speed = np.hypot(vx, vy)
        block_mean = float(speed[-rows_per_block:].mean())
        if block_mean < stop_speed_m_s or blocks >= max_blocks:
            break
    stop_reason = "slowed" if block_mean < stop_speed_m_s else "capped"
    trajectory = pd.DataFrame({
        "step": np.rint(t / 1e-6).astype(np.int64), "time_s": t, "x_m": x, "y_m": y,
        "vx_m_s": vx, "vy_m_s": vy, "omega_rad_s": omega_z})
    stop = {"blocks_run": blocks, "stop_reason": stop_reason,
            "last_block_mean_speed_m_s": block_mean}
    return trajectory, stop


class _FakeWindow:
    """The window as the registry's features read it (vocabulary.WindowData), computed here
    with numpy alone (np.interp, np.polyfit), independently of penetration.analysis."""

    def __init__(self, trajectory: pd.DataFrame, window_s: float, early: tuple, late: tuple):
        self.trajectory, self.t = trajectory, trajectory["time_s"].to_numpy()
        self.end_s = window_s
        self.early_s = (early[0] * window_s, early[1] * window_s)
        self.late_s = (late[0] * window_s, late[1] * window_s)

    def value(self, column, t_s):
        return float(np.interp(t_s, self.t, self.trajectory[column].to_numpy()))

    def first(self, column):
        return float(self.trajectory[column].iloc[0])

    def slope(self, column, t0_s, t1_s):
        inside = (self.t >= t0_s - 1e-9) & (self.t <= t1_s + 1e-9)
        return float(np.polyfit(self.t[inside], self.trajectory[column].to_numpy()[inside], 1)[0])


def window_features(trajectory: pd.DataFrame, window_s: float, early: tuple, late: tuple) -> dict:
    """Every registered feature (vocabulary.FEATURES) of the window."""
    window = _FakeWindow(trajectory, window_s, early, late)
    return {feature.column: feature.compute(window) for feature in FEATURES}


# -------------------------------------------------------------------------------------- models

def fit_models(drops: pd.DataFrame, features: pd.DataFrame, window_s: float, config: dict,
               out_dir: Path, full: bool) -> list[dict]:
    """Fixed-hyperparameter Ridge and RF on one window; writes the four model artifacts.

    Subsets and permutation importances (slow) only when `full`; other windows get rows of the
    main window's kinds with the same columns so every file exists.
    """
    from sklearn.ensemble import RandomForestRegressor
    from sklearn.inspection import permutation_importance
    from sklearn.linear_model import Ridge
    from sklearn.metrics import mean_absolute_error, mean_squared_error, r2_score
    from sklearn.model_selection import KFold, cross_val_score, train_test_split
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler

    mcfg = config["models"]
    window = features[np.isclose(features["window_s"], window_s)]
    table = drops[drops["included"]].merge(window, on=["drop_id", "density_key"])
    train, test = train_test_split(table, test_size=mcfg["test_fraction"],
                                   random_state=mcfg["split_seed"])
    n_folds = min(mcfg["cv_folds"], len(train))
    folds = KFold(n_folds, shuffle=True, random_state=mcfg["random_state"])
    # A grid search would only slow the fake down: the paper's best values, with a small forest.
    best = {"ridge": {"alpha": 0.01},
            "random_forest": {"n_estimators": 300, "max_depth": 5, "min_samples_leaf": 2}}

    def build(name):
        if name == "ridge":
            return make_pipeline(StandardScaler(), Ridge(alpha=best["ridge"]["alpha"]))
        return make_pipeline(StandardScaler(), RandomForestRegressor(
            n_estimators=15, max_depth=5, min_samples_leaf=2,
            random_state=mcfg["random_state"], n_jobs=1))

    def scores(model, columns):
        x_train, y_train = train[columns], train["penetration_depth_m"]
        x_test, y_test = test[columns], test["penetration_depth_m"]
        cv = cross_val_score(model, x_train, y_train, cv=folds, scoring="r2")
        model.fit(x_train, y_train)
        pred_train, pred_test = model.predict(x_train), model.predict(x_test)
        return {
            "cv_r2_mean": float(np.mean(cv)), "cv_r2_std": float(np.std(cv)),
            "train_r2": float(r2_score(y_train, pred_train)),
            "test_r2": float(r2_score(y_test, pred_test)),
            "test_mae_m": float(mean_absolute_error(y_test, pred_test)),
            "test_rmse_m": float(math.sqrt(mean_squared_error(y_test, pred_test))),
            "fraction_within_10pct": float(np.mean(np.abs(pred_test / y_test - 1) <= 0.10)),
        }, pred_train, pred_test

    metrics = {"window_s": window_s, "n_train": len(train), "n_test": len(test),
               "features": FEATURE_COLUMNS, "models": {}}
    prediction_rows, importance_rows, subset_rows, sweep_rows = [], [], [], []
    for name in ("ridge", "random_forest"):
        model = build(name)
        result, pred_train, pred_test = scores(model, FEATURE_COLUMNS)
        metrics["models"][name] = {"best_params": best[name], **result}
        sweep_rows.append({"window_s": window_s, "model": name,
                           **{k: result[k] for k in ("cv_r2_mean", "cv_r2_std", "test_r2",
                                                    "test_mae_m", "test_rmse_m")}})
        for split, part, pred in (("train", train, pred_train), ("test", test, pred_test)):
            real = part["penetration_depth_m"].to_numpy()
            prediction_rows.append(pd.DataFrame({
                "drop_id": part["drop_id"].to_numpy(), "density_kg_m3": part["density_kg_m3"],
                "split": split, "model": name, "real_m": real, "predicted_m": pred,
                "normalised_residual": (pred - real) / real}))
        estimator = model[-1]
        if name == "ridge":
            for feature, value in zip(FEATURE_COLUMNS, estimator.coef_):
                importance_rows.append({"model": name, "feature": feature,
                                        "kind": "coefficient", "value": value, "std": 0.0})
        else:
            for feature, value in zip(FEATURE_COLUMNS, estimator.feature_importances_):
                importance_rows.append({"model": name, "feature": feature, "kind": "impurity",
                                        "value": value, "std": 0.0})
        if not full:
            continue
        perm = permutation_importance(model, test[FEATURE_COLUMNS], test["penetration_depth_m"],
                                      n_repeats=3, random_state=0)
        for feature, value, std in zip(FEATURE_COLUMNS, perm.importances_mean,
                                       perm.importances_std):
            importance_rows.append({"model": name, "feature": feature, "kind": "permutation",
                                    "value": value, "std": std})
        for subset, columns in mcfg["subsets"].items():
            result, _, _ = scores(build(name), list(columns))
            for mode in ("fixed_hyperparameters", "retuned"):
                subset_rows.append({"subset": subset, "features": ",".join(columns),
                                    "model": name, "mode": mode,
                                    "cv_r2_mean": result["cv_r2_mean"],
                                    "test_r2": result["test_r2"],
                                    "test_mae_m": result["test_mae_m"],
                                    "test_rmse_m": result["test_rmse_m"]})
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "metrics.json").write_text(json.dumps(metrics, indent=2))
    pd.concat(prediction_rows).to_csv(out_dir / "predictions.csv", index=False)
    pd.DataFrame(importance_rows).to_csv(out_dir / "importances.csv", index=False)
    pd.DataFrame(subset_rows).to_csv(out_dir / "subsets.csv", index=False)
    return sweep_rows


# ---------------------------------------------------------------------------------------- tree

def write_benchmark(path: Path, wall_s: float, cpu_s: float, max_rss_mb: float) -> None:
    """A Snakemake benchmark file as Snakemake 8 writes it (tab-separated, one row)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    minutes, seconds = divmod(int(wall_s), 60)
    path.write_text("s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"
                    f"{wall_s:.2f}\t0:{minutes:02d}:{seconds:02d}\t{max_rss_mb:.2f}\t627.33\t87.15\t100.93\t"
                    f"0.04\t8.20\t68.85\t{cpu_s:.2f}\n")


def make_fake_results(root: str | Path, config: dict | None = None, n_drops: int | None = None,
                      seed: int = 7, capped_drop: bool = True,
                      all_snapshots: bool = True,
                      densities_kg_m3: list[float] | None = None) -> dict:
    """Write a fake <results> tree under `root`; return {"config", "density_keys", "root"}.

    Files: bed/bed.json, bed/grains.csv, campaign/densities.csv,
    drops/rho_<key>/{snapshot_050ms.csv, snapshot_final.csv, stop.json},
    trajectories/rho_<key>.csv.gz, dataset/{drops.csv, features.csv},
    models/window_<ms>ms/{metrics.json, predictions.csv, importances.csv, subsets.csv},
    models/sweep.csv, benchmarks/{bed/settle.tsv, drops/rho_<key>.tsv}.
    densities_kg_m3 replaces the random draw (e.g. the campaign's own densities, so that a
    Snakemake run over the fake tree finds the files its DENSITY_KEYS name).
    all_snapshots=False writes the two bed snapshots only for the densest drop (the one the
    schematic draws), which saves most of the writing time in tests.
    """
    root = Path(root)
    config = load_config() if config is None else config
    config = {**config, "results_dir": str(root)}
    rng = np.random.default_rng(seed)
    n_drops = config["campaign"]["size"] if n_drops is None else n_drops
    radius = config["drop"]["intruder_radius_m"]
    fcfg = config["features"]

    grains = fake_bed(config, rng)
    y_sup = float((grains["y_m"] + grains["radius_m"]).max())
    box_x = config["bed"]["box_x_m"]
    grain_area = float(np.sum(np.pi * grains["radius_m"] ** 2))
    (root / "bed").mkdir(parents=True, exist_ok=True)
    grains.to_csv(root / "bed" / "grains.csv", index=False)
    bed_meta = {
        "grain_count": len(grains), "y_sup_m": y_sup,
        "packing_fraction": grain_area / (box_x * y_sup),
        "kinetic_energy_J": 7.3e-12, "max_grain_speed_m_s": 4.1e-5, "steps": 352001,
        "physical_time_s": 0.352, "wall_time_s": 118.4,
        "liggghts_version": ("LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0, compiled 2022-01-26-19:42:32 by "
                             "buildd, git commit unknown) [fake_results]"),
        "box_x_m": box_x, "box_y_m": config["bed"]["box_y_m"],
        "timestep_s": config["simulation"]["timestep_s"],
    }
    (root / "bed" / "bed.json").write_text(json.dumps(bed_meta, indent=2))
    write_benchmark(root / "benchmarks" / "bed" / "settle.tsv", bed_meta["wall_time_s"] + 2.0, 110.2, 129.8)

    cfg_campaign = config["campaign"]
    densities = rng.uniform(cfg_campaign["density_min_kg_m3"], cfg_campaign["density_max_kg_m3"],
                            n_drops)
    if densities_kg_m3 is not None:
        densities = np.asarray(densities_kg_m3, dtype=float)
        n_drops = len(densities)
    keys = [f"{rho:.3f}" for rho in densities]
    campaign = pd.DataFrame({"drop_id": np.arange(n_drops), "density_key": keys,
                             "density_kg_m3": [float(k) for k in keys]})
    (root / "campaign").mkdir(parents=True, exist_ok=True)
    campaign.to_csv(root / "campaign" / "densities.csv", index=False)

    densities_rounded = campaign["density_kg_m3"].tolist()
    x0, y0 = box_x / 2, y_sup + radius + config["drop"]["gap_m"]
    capped_id = int(np.argsort(densities)[n_drops // 2]) if capped_drop and n_drops > 4 else -1
    drop_rows, feature_rows = [], []
    (root / "trajectories").mkdir(parents=True, exist_ok=True)
    for drop_id, key, rho in campaign.itertuples(index=False):
        t_contact = float(rng.normal(0.02616, 0.0004))
        trajectory, stop = fake_trajectory(
            rho, x0, y0, t_contact, radius, config["drop"]["block_time_s"],
            config["simulation"]["output_interval_s"], config["drop"]["stop_speed_m_s"],
            config["drop"]["max_blocks"], drop_id == capped_id, rng)
        trajectory.to_csv(root / "trajectories" / f"rho_{key}.csv.gz", index=False,
                          float_format="%.9g")
        drop_dir = root / "drops" / f"rho_{key}"
        drop_dir.mkdir(parents=True, exist_ok=True)
        mass = rho * 4.0 / 3.0 * math.pi * radius**3
        wall = 35.0 * stop["blocks_run"] + rng.uniform(0, 5)
        (drop_dir / "stop.json").write_text(json.dumps({
            "density_kg_m3": rho, **stop, "intruder_mass_kg": mass, "intruder_radius_m": radius,
            "intruder_x0_m": x0, "intruder_y0_m": y0, "wall_time_s": wall,
            "physical_time_s": float(trajectory["time_s"].iloc[-1]),
            "steps": int(round(float(trajectory["time_s"].iloc[-1]) / config["simulation"]["timestep_s"]))},
            indent=2))
        write_benchmark(root / "benchmarks" / "drops" / f"rho_{key}.tsv", wall + 1.5, 0.97 * wall, 130.5)
        snapshot_time = config["drop"]["snapshot_time_s"]
        snapshots = (("snapshot_050ms.csv", snapshot_time),
                     ("snapshot_final.csv", float(trajectory["time_s"].iloc[-1])))
        if not all_snapshots and rho != max(densities_rounded):
            snapshots = ()
        for name, time in snapshots:
            xi = float(np.interp(time, trajectory["time_s"], trajectory["x_m"]))
            yi = float(np.interp(time, trajectory["time_s"], trajectory["y_m"]))
            bed_now = push_out_of_intruder(grains, xi, yi, radius)
            bed_now.insert(1, "type", 1)
            intruder = pd.DataFrame({"id": [len(grains) + 1], "type": [2], "x_m": [xi],
                                     "y_m": [yi], "radius_m": [radius]})
            pd.concat([bed_now, intruder]).to_csv(drop_dir / name, index=False,
                                                  float_format="%.9g")

        lowest = int(trajectory["y_m"].idxmin())
        free_fall = y0 - 0.5 * GRAVITY_M_S2 * trajectory["time_s"] ** 2
        departed = np.abs(trajectory["y_m"] - free_fall) > fcfg["free_fall_tolerance_m"]
        drop_rows.append({
            "drop_id": drop_id, "density_key": key, "density_kg_m3": rho,
            "penetration_depth_m": y_sup - float(trajectory["y_m"].iloc[lowest]),
            "time_of_max_penetration_s": float(trajectory["time_s"].iloc[lowest]),
            "stop_reason": stop["stop_reason"], "blocks_run": stop["blocks_run"],
            "last_block_mean_speed_m_s": stop["last_block_mean_speed_m_s"],
            "contact_time_geometric_s": t_contact - float(rng.uniform(0, 2e-4)),
            "contact_time_kinematic_s": float(trajectory["time_s"][departed].iloc[0]),
            "wall_time_s": wall,
            "included": not (stop["stop_reason"] == "capped"
                             and config["drop"].get("capped_drops", "exclude") == "exclude"),
        })
        for window_s in fcfg["windows_s"]:
            feature_rows.append({"drop_id": drop_id, "density_key": key, "window_s": window_s,
                                 **window_features(trajectory, window_s,
                                                   fcfg["early_subwindow_fraction"],
                                                   fcfg["late_subwindow_fraction"])})
    drops = pd.DataFrame(drop_rows)
    features = pd.DataFrame(feature_rows)
    (root / "dataset").mkdir(parents=True, exist_ok=True)
    drops.to_csv(root / "dataset" / "drops.csv", index=False)
    features.to_csv(root / "dataset" / "features.csv", index=False)

    sweep_rows = []
    for window_s in fcfg["windows_s"]:
        ms = int(round(window_s * 1000))
        sweep_rows += fit_models(drops, features, window_s, config,
                                 root / "models" / f"window_{ms:03d}ms",
                                 full=math.isclose(window_s, fcfg["main_window_s"]))
    pd.DataFrame(sweep_rows).to_csv(root / "models" / "sweep.csv", index=False)
    return {"config": config, "density_keys": keys, "root": root}



# ------------------------------------------------------------------------- beyond the paper

def _fake_drop_rows(densities, config, y_sup, rng, first_id, late_seed=None):
    """Label and main-window features of fake drops (extra drops or replicate members)."""
    radius = config["drop"]["intruder_radius_m"]
    fcfg = config["features"]
    x0, y0 = config["bed"]["box_x_m"] / 2, y_sup + radius + config["drop"]["gap_m"]
    drops, features = [], []
    for k, rho in enumerate(densities):
        trajectory, stop = fake_trajectory(
            rho, x0, y0, 0.02616, radius, config["drop"]["block_time_s"],
            config["simulation"]["output_interval_s"], config["drop"]["stop_speed_m_s"],
            config["drop"]["max_blocks"], False, rng)
        lowest = int(trajectory["y_m"].idxmin())
        drops.append({"drop_id": first_id + k, "density_key": f"{rho:.3f}", "density_kg_m3": rho,
                      "penetration_depth_m": y_sup - float(trajectory["y_m"].iloc[lowest]),
                      "time_of_max_penetration_s": float(trajectory["time_s"].iloc[lowest]),
                      "stop_reason": stop["stop_reason"], "included": True})
        features.append({"drop_id": first_id + k, "density_key": f"{rho:.3f}",
                         "window_s": fcfg["main_window_s"],
                         **window_features(trajectory, fcfg["main_window_s"],
                                           fcfg["early_subwindow_fraction"],
                                           fcfg["late_subwindow_fraction"])})
    return pd.DataFrame(drops), pd.DataFrame(features)


def make_fake_beyond(root: str | Path, config: dict, members: bool = True,
                     seed: int = 17) -> dict[str, Path]:
    """The "Beyond the paper" artifacts of a fake tree (after make_fake_results), computed by
    the real package code with small settings: beyond/kd, beyond/extrapolation (with fake
    extra drops), beyond/uncertainty, beyond/noise_floor and, with ``members``, fake
    replicate drops in ensembles/timestep/members.csv. Returns the artifact paths by name."""
    from penetration.learning import evaluation
    from penetration.learning import katsuragi_durian as kd
    from penetration.learning import models
    from penetration.learning import noise_floor
    from penetration.config import _fill_defaults, load_schema

    root = Path(root)
    config = json.loads(json.dumps(config))
    _fill_defaults(config, load_schema())
    beyond = config["beyond"]
    beyond["kd"]["ell_grid_m_s2"] = {"min": 2.0, "max": 40.0, "count": 5}
    ucfg = beyond["uncertainty"]
    ucfg.update({"bootstrap_resamples": 200, "kfold_repeats": 2, "learning_curve_repeats": 1})
    ucfg["learning_curve_sizes"] = ucfg["learning_curve_sizes"][::3]
    rng = np.random.default_rng(seed)
    bed = json.loads((root / "bed" / "bed.json").read_text())
    window = config["features"]["main_window_s"]
    drops = read_drops(root / "dataset" / "drops.csv")
    table = evaluation.campaign_table(drops, read_features(root / "dataset" / "features.csv"),
                                      window)
    keys = drops.set_index("drop_id").loc[table.index, "density_key"]
    trajectories = [pd.read_csv(root / "trajectories" / f"rho_{k}.csv.gz") for k in keys]
    out = root / "beyond"
    paths = {name: out / rel for name, rel in {
        "profiles": "kd/profiles.csv", "fit": "kd/fit.json", "kd_predictions": "kd/predictions.csv",
        "comparison": "kd/comparison.csv", "extra_drops": "extrapolation/dataset/drops.csv",
        "extra_features": "extrapolation/dataset/features.csv",
        "extrapolation_predictions": "extrapolation/predictions.csv",
        "extrapolation": "extrapolation/metrics.csv", "details": "extrapolation/details.json",
        "bootstrap": "uncertainty/bootstrap.csv", "folds": "uncertainty/kfold_folds.csv",
        "out_of_fold": "uncertainty/kfold_out_of_fold.csv", "kfold": "uncertainty/kfold_summary.csv",
        "curve_raw": "uncertainty/learning_curve.csv",
        "curve": "uncertainty/learning_curve_summary.csv", "noise": "noise_floor/noise_floor.json",
        "statistics": "noise_floor/statistics.csv"}.items()}
    for path in paths.values():
        path.parent.mkdir(parents=True, exist_ok=True)

    kcfg = beyond["kd"]
    profiles = kd.trajectory_profiles(
        table.index, trajectories, table, bed["y_sup_m"], kd.Windows.from_config(config["features"]),
        evaluation.ell_grid(kcfg), config["drop"]["intruder_radius_m"],
        config["simulation"]["gravity_m_s2"], kcfg["profile_step_s"], coarse_points=9,
        refinements=12)
    profiles.to_csv(paths["profiles"], index=False)
    metrics_path = root / "models" / f"window_{round(window * 1000):03d}ms"
    campaign = evaluation.load_campaign(config, root / "dataset" / "drops.csv",
                                        root / "dataset" / "features.csv", paths["profiles"],
                                        root / "bed" / "bed.json", metrics_path / "metrics.json")
    # The fake tree's predictions.csv comes from its own split (train_test_split on the table
    # rows); the KD comparison needs the models' split, so refit both models on it.
    train_ids, test_ids = evaluation.paper_split(campaign, config["models"])
    shipped = []
    for name in MODEL_KEYS:
        for split, ids in (("train", train_ids), ("test", test_ids)):
            part = campaign.table.loc[ids]
            predicted = evaluation.fit_predict(name, campaign, train_ids, part)
            shipped.append(pd.DataFrame({
                "drop_id": ids, "density_kg_m3": part["density_kg_m3"].to_numpy(),
                "split": split, "model": name, "real_m": part["penetration_depth_m"].to_numpy(),
                "predicted_m": predicted,
                "normalised_residual": models.normalised_residual(
                    predicted, part["penetration_depth_m"].to_numpy())}))
    record, predictions, comparison = evaluation.baseline_comparison(
        campaign, config["models"], pd.concat(shipped, ignore_index=True))
    paths["fit"].write_text(json.dumps(record, indent=2))
    predictions.to_csv(paths["kd_predictions"], index=False)
    comparison.to_csv(paths["comparison"], index=False)

    extra_drops, extra_features = _fake_drop_rows(
        beyond["extrapolation"]["densities_kg_m3"], config, bed["y_sup_m"], rng, 100000)
    extra_drops.to_csv(paths["extra_drops"], index=False)
    extra_features.to_csv(paths["extra_features"], index=False)
    small_grid = {**config["models"], "random_forest": {"n_estimators": [20], "max_depth": [3, 5],
                                                        "min_samples_leaf": [2]}}
    extra_predictions, extra_metrics, details = evaluation.extrapolation(
        campaign, evaluation.extra_table(extra_drops, extra_features, window),
        beyond["extrapolation"]["train_below_kg_m3"], train_ids, small_grid)
    extra_predictions.to_csv(paths["extrapolation_predictions"], index=False)
    extra_metrics.to_csv(paths["extrapolation"], index=False)
    paths["details"].write_text(json.dumps(details, indent=2))

    test = predictions[predictions["split"] == "test"]
    wide = test.pivot(index="drop_id", columns="model", values="predicted_m")
    real = test.drop_duplicates("drop_id").set_index("drop_id").loc[wide.index, "real_m"]
    evaluation.paired_bootstrap(real.to_numpy(), {m: wide[m].to_numpy()
                                                  for m in evaluation.MODEL_ORDER},
                                ucfg["bootstrap_resamples"], ucfg["seed"], ucfg["confidence"],
                                evaluation.DIFFERENCES).to_csv(paths["bootstrap"], index=False)
    folds, out_of_fold = evaluation.repeated_kfold(campaign, evaluation.MODEL_ORDER,
                                                   ucfg["kfold_repeats"], ucfg["kfold_splits"],
                                                   ucfg["seed"])
    folds.to_csv(paths["folds"], index=False)
    out_of_fold.to_csv(paths["out_of_fold"], index=False)
    evaluation.summarise_folds(folds, out_of_fold, ucfg["confidence"]).to_csv(paths["kfold"],
                                                                             index=False)
    curve = evaluation.learning_curve(campaign, evaluation.MODEL_ORDER,
                                      ucfg["learning_curve_sizes"], ucfg["learning_curve_repeats"],
                                      ucfg["kfold_splits"], ucfg["seed"])
    curve.to_csv(paths["curve_raw"], index=False)
    evaluation.summarise_learning_curve(curve, ucfg["confidence"]).to_csv(paths["curve"],
                                                                         index=False)

    member_table = None
    if members:
        densities = [rho for rho in (10.0, 27.5, 45.0) for _ in range(5)]
        member_drops, member_features = _fake_drop_rows(densities, config, bed["y_sup_m"], rng, 0)
        member_table = member_drops.merge(member_features.drop(columns="density_key"),
                                          on="drop_id")
        member_table.insert(0, "setting", beyond["noise_floor"]["reference_setting"])
        member_table["x0_offset_m"] = np.tile([-1e-6, -5e-7, 0.0, 5e-7, 1e-6], 3)
        member_table["timestep_s"] = config["simulation"]["timestep_s"]
        paths["members"] = root / "ensembles" / "timestep" / "members.csv"
        paths["members"].parent.mkdir(parents=True, exist_ok=True)
        member_table.to_csv(paths["members"], index=False)
    splits = evaluation.kfold_splits(table.index, ucfg["kfold_repeats"], ucfg["kfold_splits"],
                                     ucfg["seed"])
    summary, statistics = noise_floor.noise_floor(
        member_table, beyond["noise_floor"]["reference_setting"], table, test_ids, splits,
        ucfg["confidence"], source="members.csv" if members else None)
    paths["noise"].write_text(json.dumps(summary, indent=2))
    statistics.to_csv(paths["statistics"], index=False)
    independent = _fake_independent_beds(root, config, drops, paths, rng, available=members)
    paths.update(_fake_prediction_intervals(root, config, paths, table, pd.concat(shipped, ignore_index=True),
                                            independent))
    paths.update(_fake_force_network(root, config, drops))
    paths["config"] = config  # the settings used (beyond section with the small overrides)
    return paths


def _fake_prediction_intervals(root: Path, config: dict, paths: dict, table: pd.DataFrame,
                               shipped: pd.DataFrame, independent: pd.DataFrame | None) -> dict[str, Path]:
    """results/prediction_intervals/ as rule prediction_intervals writes it, by the package's own
    study with one-point grids for the further models, 3 CV+ folds and one K-fold repeat."""
    from penetration.learning import evaluation, prediction_intervals

    config = json.loads(json.dumps(config))
    config["models"].update(hist_gradient_boosting={"learning_rate": [0.1], "max_iter": [20], "max_leaf_nodes": [7],
                                                    "min_samples_leaf": [2]},
                            gaussian_process={"length_scales": ["shared"]},
                            k_nearest_neighbours={"n_neighbors": [2], "weights": ["uniform"]})
    config["prediction_intervals"]["cv_plus_folds"] = 3
    if len(table) < 20:  # the reduced tree: 3 training drops after the fake's exclusions calibrate one
        config["prediction_intervals"].update(confidence_levels=[0.5], calibration_fraction=0.34)
    config["beyond"]["uncertainty"]["kfold_repeats"] = 1
    window = config["features"]["main_window_s"]
    metrics = json.loads((root / "models" / f"window_{round(window * 1000):03d}ms" / "metrics.json").read_text())
    noise = json.loads(paths["noise"].read_text())
    extra = evaluation.extra_table(read_drops(paths["extra_drops"]), read_features(paths["extra_features"]), window)
    study = prediction_intervals.run(config, table, metrics, shipped, independent, extra,
                                     pd.read_csv(paths["statistics"]) if noise.get("available") else None)
    out = root / "prediction_intervals"
    out.mkdir(parents=True, exist_ok=True)
    written = {"intervals": out / "intervals.csv.gz", "interval_coverage": out / "coverage.csv",
               "interval_models": out / "models.csv", "interval_summary": out / "summary.json"}
    prediction_intervals.write_intervals(written["intervals"], study.intervals)
    study.coverage.to_csv(written["interval_coverage"], index=False)
    study.models.to_csv(written["interval_models"], index=False)
    written["interval_summary"].write_text(json.dumps(study.summary))
    return written


def _fake_independent_beds(root: Path, config: dict, drops: pd.DataFrame, paths: dict, rng,
                           available: bool) -> pd.DataFrame | None:
    """beyond/independent_beds/* as rule independent_beds writes them: twins of the first (up to
    30) campaign drops, each on a fake bed of its own; with available=False the "not available"
    files of a campaign without that run. Returns the twins' model table (None without them)."""
    from penetration.learning import bed_comparison
    from penetration.learning import evaluation

    out = root / "beyond" / "independent_beds"
    out.mkdir(parents=True, exist_ok=True)
    names = ("summary", "paired", "scores", "bootstrap", "folds", "ranking")
    paths.update({f"beds_{name}": out / f"{name}.{'json' if name == 'summary' else 'csv'}" for name in names})
    if not available:
        paths["beds_summary"].write_text(json.dumps({"available": False, "source": None}))
        for name, columns in (("paired", bed_comparison.PAIRED_COLUMNS), ("scores", bed_comparison.SCORE_COLUMNS),
                              ("bootstrap", bed_comparison.BOOTSTRAP_COLUMNS),
                              ("folds", bed_comparison.FOLD_COLUMNS), ("ranking", bed_comparison.RANKING_COLUMNS)):
            pd.DataFrame(columns=columns).to_csv(paths[f"beds_{name}"], index=False)
        return None
    bed = json.loads((root / "bed" / "bed.json").read_text())
    first = drops.sort_values("drop_id").head(30)
    twin_drops, twin_features = _fake_drop_rows(list(first["density_kg_m3"]), config, bed["y_sup_m"], rng, 0)
    twin_drops["bed_id"] = np.arange(len(twin_drops))
    twin_drops["bed_y_sup_m"] = bed["y_sup_m"] + rng.normal(0, 3e-4, len(twin_drops))
    twin_drops["contact_time_geometric_s"] = 0.026 + rng.normal(0, 1e-3, len(twin_drops))
    twin_drops["density_key"] = list(first["density_key"])
    twin_features["density_key"] = list(first["density_key"])
    window = config["features"]["main_window_s"]
    metrics = json.loads((root / "models" / f"window_{round(window * 1000):03d}ms" / "metrics.json").read_text())
    noise = json.loads(paths["noise"].read_text())
    result = bed_comparison.compare(
        read_drops(root / "dataset" / "drops.csv"), read_features(root / "dataset" / "features.csv"),
        twin_drops, twin_features, evaluation.hyperparameters_of(metrics), window,
        config["beyond"]["uncertainty"], int(config["models"]["random_state"]),
        pd.read_csv(paths["statistics"]) if noise.get("available") else None)
    paths["beds_summary"].write_text(json.dumps({"available": True, "source": "fake", **result["summary"]}))
    for name in names[1:]:
        result[name].to_csv(paths[f"beds_{name}"], index=False)
    return evaluation.campaign_table(twin_drops, twin_features, window)


if __name__ == "__main__":
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/fake_results")
    count = int(sys.argv[2]) if len(sys.argv) > 2 else None
    made = make_fake_results(out, n_drops=count)
    drops_table = pd.read_csv(out / "dataset" / "drops.csv")
    print(drops_table[["density_kg_m3", "penetration_depth_m", "contact_time_geometric_s",
                       "blocks_run", "stop_reason"]].describe())
    print(json.dumps(json.loads((out / "models" / "window_050ms" / "metrics.json").read_text())
                     ["models"], indent=1))


def _fake_network_frames(rho: float, trajectory: pd.DataFrame, contact_s: float, end_s: float,
                         intruder_radius_m: float) -> list:
    """Visual-dump frames of a toy bed every 5 ms: a column of ten grains under the intruder and
    five beside it; after contact the intruder pushes on the column, and the loaded part of the
    column grows and shrinks with time, deeper for a heavier intruder (a flickering chain)."""
    from penetration.analysis.force_network import Frame

    r = 0.001
    xy = [(0.05, r + 2 * r * i) for i in range(10)] + [(0.02, r + 2 * r * i) for i in range(5)]
    pairs = [(i, i + 1) for i in range(9)] + [(i, i + 1) for i in range(10, 14)]
    rest = [1e-6 * (10 - i) for i in range(9)] + [1e-6 * (5 - i) for i in range(4)]
    frames = []
    for step, t in enumerate(np.arange(0.0, end_s + 0.005, 0.005)):
        y = float(np.interp(t, trajectory["time_s"], trajectory["y_m"]))
        grains = pd.DataFrame({"id": np.arange(1, 17), "type": [1] * 15 + [2],
                               "x": [p[0] for p in xy] + [0.05], "y": [p[1] for p in xy] + [y],
                               "vx": 0.0, "vy": [0.0] * 15 + [-0.1], "radius": [r] * 15 + [intruder_radius_m]})
        first, second, force = [a for a, _ in pairs], [b for _, b in pairs], list(rest)
        if t >= contact_s:
            loaded = min(9, 1 + int(9 * rho / 45 * abs(math.sin(2 * math.pi * (t - contact_s) / 0.02))))
            push = 5e-6 * rho / 10
            force = [f + push if 9 - i <= loaded and i < 9 else f for i, f in enumerate(force)]
            first, second, force = first + [9], second + [15], force + [push]
        forces = np.column_stack([np.zeros(len(force)), np.asarray(force)])
        frames.append(Frame(step * 5000, float(t), grains, np.asarray(first), np.asarray(second), forces,
                            np.full(len(force), 1e-7)))
    return frames


def _fake_force_network(root: Path, config: dict, drops: pd.DataFrame) -> dict[str, Path]:
    """results/force_network/ as rules force_network and force_chains write it, from toy frames
    (_fake_network_frames) through the package's own reduction, for the figure and the TeX."""
    from penetration.analysis import force_chains, force_network

    visual = config["visual"]
    keys = force_chains.spread_keys(list(drops["density_key"]), list(drops["density_kg_m3"]), visual["network_drops"])
    window = config["features"]["main_window_s"]
    statistics = []
    for key in keys:
        row = drops.loc[drops["density_key"] == key].iloc[0]
        trajectory = pd.read_csv(root / "trajectories" / f"rho_{key}.csv.gz")
        frames = _fake_network_frames(row["density_kg_m3"], trajectory, row["contact_time_kinematic_s"],
                                      max(row["time_of_max_penetration_s"], window) + 0.005,
                                      config["drop"]["intruder_radius_m"])
        times = force_network.instant_times_s(row["contact_time_kinematic_s"], window,
                                              row["time_of_max_penetration_s"], visual["early_offset_s"])
        table, instants = force_network.drop_network(frames, times, visual["loaded_excess_factor"])
        folder = root / "force_network" / f"rho_{key}"
        folder.mkdir(parents=True, exist_ok=True)
        table.to_csv(folder / "statistics.csv", index=False)
        instants.to_csv(folder / "instants.csv.gz", index=False)
        (folder / "visual.json").write_text(json.dumps({"same_as_drop": True, "cpu_time_s": 1.0}))
        statistics.append(table)
    features = read_features(root / "dataset" / "features.csv")
    network = force_chains.network_drops(keys, statistics, drops, features, window, config["drop"]["intruder_radius_m"])
    network.to_csv(root / "force_network" / "drops.csv", index=False)
    summary = force_chains.summary(network, window, visual["early_offset_s"])
    (root / "force_network" / "summary.json").write_text(json.dumps(summary))
    return {"network_summary": root / "force_network" / "summary.json",
            "network_drops": root / "force_network" / "drops.csv",
            "network_records": [root / "force_network" / f"rho_{key}" / "visual.json" for key in keys]}
