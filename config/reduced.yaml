# Reduced bed for CI, `make demo` and the end-to-end test: the same workflow on ~600 grains in a
# 0.05 m x 0.12 m box, a smaller intruder and a handful of short drops (a few minutes in all).
results_dir: results/reduced

# The per-contact path (every drop before 2026-12-21), as a config without these keys reads:
# the tests and tools that load this file on its own (penetration.config.load_config) and
# Snakemake, which merges it onto config.yaml's fast path, then run the same drops.
# tests/test_fast_drops.py runs the fast path on this bed against these drops.
liggghts:
  hooke_constants: per_contact

bed:
  box_x_m: 0.05
  box_y_m: 0.12
  grain_count: 600
  grain_density_kg_m3: 30.0
  grain_diameter_mean_m: 0.002
  grain_diameter_relative_spread: 0.10
  size_classes: 5
  insert_height_m: 0.11
  seed: 15485863
  ke_threshold_paper_J: 1.0e-9
  ke_threshold_rest_J: 1.0e-11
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

drop:
  shared_free_fall: false
  intruder_radius_m: 0.005
  placement: gap
  gap_m: 0.001
  block_time_s: 0.05
  stop_speed_m_s: 0.01
  max_blocks: 4
  snapshot_time_s: 0.05

campaign:
  size: 8
  density_min_kg_m3: 10.0
  density_max_kg_m3: 45.0
  seed: 20250101

features:
  windows_s: [0.020, 0.030, 0.050]
  main_window_s: 0.050
  early_subwindow_fraction: [0.6, 0.8]
  late_subwindow_fraction: [0.8, 1.0]
  free_fall_tolerance_m: 1.0e-6

models:
  test_fraction: 0.25
  split_seed: 12345
  cv_folds: 3
  random_state: 12345
  n_jobs: 2
  ridge_alpha: [1.0e-2, 1.0, 100.0]
  random_forest:
    n_estimators: [50]
    max_depth: [3, null]
    min_samples_leaf: [1, 2]
  hist_gradient_boosting:
    learning_rate: [0.1]
    max_iter: [50]
    max_leaf_nodes: [7]
    min_samples_leaf: [2]
  gaussian_process:
    length_scales: [shared]
  # A CV+ fold of the extrapolation's training drops holds two.
  k_nearest_neighbours:
    n_neighbors: [1, 2]
    weights: [uniform]
  subsets:
    y_only: [y_m]
    y_ay_early_vy: [y_m, ay_early_m_s2, vy_m_s]
    all_six: [y_m, vy_m_s, vx_m_s, dx_m, ay_early_m_s2, ay_late_m_s2]

figures:
  dpi: 100

# Prediction intervals from 6 training drops (4 in a K-fold): half of them calibrate the split
# conformal, enough for 60 % (90 % needs 9), and 3 CV+ folds.
prediction_intervals:
  confidence_levels: [0.6, 0.5]
  calibration_fraction: 0.5
  cv_plus_folds: 3

# The report's force network from two drops (the lightest and the heaviest), each run again with
# the visual dump.
visual:
  network_drops: 2

# Beyond the paper on the small campaign: one extra drop, small resampling studies, no
# replicate drops (the noise floor is reported as not available).
beyond:
  kd:
    ell_grid_m_s2: {min: 2.0, max: 40.0, count: 9}
  extrapolation:
    train_below_kg_m3: 30.0
    densities_kg_m3: [55.0]
  uncertainty:
    bootstrap_resamples: 200
    kfold_repeats: 2
    kfold_splits: 2
    learning_curve_sizes: [2, 4]
    learning_curve_repeats: 1
  noise_floor:
    members_csv: null
