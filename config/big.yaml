# Big bed: ten times the grains of the paper's bed (27 000), the box scaled by sqrt(10) in both
# directions (0.316 m wide, the settled bed ~0.33 m deep instead of 0.10 x 0.106 m). Same grains,
# material, intruder, drops, features, models and Beyond-the-paper settings as config.yaml
# (without the noise floor: no replicate drops of this bed), so only the bed size differs:
# the side walls move from 5 to 16 intruder radii away, and the bottom from ~3 to ~27 radii
# below the deepest penetration (65 mm). Scaling only the width (1 m x 0.106 m) would keep the
# paper's bottom effect and spend most of the work on grains the intruder never moves.
# Meant for a cluster (docs/cluster.md, "The big bed"): costs there, measured on the
# 2-core development machine (settle and one drop extrapolated from short runs).
#   .venv/bin/snakemake --profile profiles/slurm --configfile config/big.yaml

results_dir: results/big

liggghts:
  executable: liggghts
  # Each run on 2 ranks, the box split into 2 slabs in x: 1.85x faster than serial (docs/cluster.md).
  # More cores per node: raise it; results change by round-off, so every run reruns.
  mpi_ranks: 2
  mpirun: mpirun

bed:
  box_x_m: 0.316
  box_y_m: 0.72
  box_z_half_m: 0.005
  grain_count: 27000
  grain_density_kg_m3: 30.0
  grain_diameter_mean_m: 0.002
  grain_diameter_relative_spread: 0.10
  size_classes: 11
  # Inserted at the paper's area fraction (~0.39) in a region 3.2x taller.
  insert_height_m: 0.70
  seed: 15485863
  # Both thresholds x10: the same kinetic energy per grain as the paper's 1e-9 J on 2700 grains.
  ke_threshold_paper_J: 1.0e-8
  ke_threshold_rest_J: 1.0e-10
  check_interval_s: 0.01
  max_settle_time_s: 3.0

material:
  youngs_modulus_Pa: 5.0e+6
  poisson_ratio: 0.3
  restitution: 0.5
  friction: 0.3
  characteristic_velocity_m_s: 1.0

simulation:
  timestep_s: 1.0e-6
  gravity_m_s2: 9.81
  output_interval_s: 5.0e-4
  neighbor_skin_m: 5.0e-4
  timestep_check_interval_s: 1.0e-3

drop:
  intruder_radius_m: 0.01
  placement: gap
  gap_m: 0.001
  absolute_y0_m: 0.116388
  block_time_s: 0.05
  stop_speed_m_s: 0.01
  max_blocks: 60
  snapshot_time_s: 0.05
  capped_drops: exclude

campaign:
  size: 100
  density_min_kg_m3: 10.0
  density_max_kg_m3: 45.0
  seed: 20250101
  extra_densities_kg_m3: []

features:
  windows_s: [0.020, 0.025, 0.030, 0.035, 0.040, 0.050, 0.060, 0.075, 0.100]
  main_window_s: 0.050
  early_subwindow_fraction: [0.6, 0.8]
  late_subwindow_fraction: [0.8, 1.0]
  free_fall_tolerance_m: 1.0e-6

models:
  test_fraction: 0.2
  split_seed: 12345
  cv_folds: 5
  random_state: 12345
  n_jobs: 2
  ridge_alpha: [1.0e-4, 1.0e-3, 1.0e-2, 1.0e-1, 1.0, 10.0, 100.0]
  random_forest:
    n_estimators: [100, 300]
    max_depth: [3, 5, 8]
    min_samples_leaf: [1, 2, 4]
  subsets:
    y_only: [y_m]
    y_ay_early_vy: [y_m, ay_early_m_s2, vy_m_s]
    all_six: [y_m, vy_m_s, vx_m_s, dx_m, ay_early_m_s2, ay_late_m_s2]

figures:
  dpi: 150
  schematic_density: max

beyond:
  kd:
    # Katsuragi-Durian bed constant ell = k/c (m/s^2): log-spaced grid searched on the
    # training drops' full trajectories.
    ell_grid_m_s2: {min: 2.0, max: 40.0, count: 25}
    profile_step_s: 1.0e-3
    integration_step_s: 5.0e-4
    max_time_s: 2.0
    deceleration_features: [ay_early_m_s2, ay_late_m_s2]
  extrapolation:
    # Train on the campaign drops below this density, test on those at or above it.
    train_below_kg_m3: 30.0
    # Extra drops outside the campaign's range, used only as an extrapolation test set (never
    # in the campaign table, its split or the models of the paper reproduction).
    densities_kg_m3: [50.0, 55.0, 60.0]
  uncertainty:
    seed: 20260109
    confidence: 0.95
    bootstrap_resamples: 1000
    kfold_repeats: 10
    kfold_splits: 5
    learning_curve_sizes: [20, 30, 40, 50, 60, 70, 80]
    # Learning-curve splits: the first repeats of the repeated K-fold (x kfold_splits folds).
    learning_curve_repeats: 2
  noise_floor:
    # No replicate drops of the big bed have been run (a study with replicates makes them,
    # e.g. studies/noise_floor.yaml with this config as the campaign's).
    members_csv: null
