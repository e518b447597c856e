# Default campaign: the paper's study (Altshuler, "Prediction of the maximum penetration of a
# circular intruder in a two-dimensional granular bed ..."). SI units throughout.
# Validated by workflow/schemas/config.schema.yaml; every key is documented there.

results_dir: results

liggghts:
  executable: liggghts
  # The Hooke constants as a table per pair of atom types, the same physics 1.5x faster
  # (studies/fast_drops.yaml; the campaign before 2026-12-21 ran per_contact: studies/per_contact_campaign.yaml).
  hooke_constants: per_type_pair

bed:
  box_x_m: 0.10
  box_y_m: 0.23
  box_z_half_m: 0.005
  grain_count: 2700
  grain_density_kg_m3: 30.0
  grain_diameter_mean_m: 0.002
  grain_diameter_relative_spread: 0.10
  size_classes: 11
  insert_height_m: 0.22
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
  # One free fall before the first contact, shared by every drop (rule free_fall).
  shared_free_fall: true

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
  # Models beside the paper's two (the prediction-interval study's second table), in the same
  # Pipeline and CV protocol; not rerun triggers of fit_models.
  hist_gradient_boosting:
    learning_rate: [0.05, 0.1]
    max_iter: [100, 300]
    max_leaf_nodes: [7, 15]
    min_samples_leaf: [5, 10]
  gaussian_process:
    length_scales: [shared, per_feature]
  k_nearest_neighbours:
    n_neighbors: [3, 5, 8, 12]
    weights: [uniform, distance]
  subsets:
    y_only: [y_m]
    y_ay_early_vy: [y_m, ay_early_m_s2, vy_m_s]
    all_six: [y_m, vy_m_s, vx_m_s, dx_m, ay_early_m_s2, ay_late_m_s2]

figures:
  dpi: 150
  schematic_density: max

# Seeing a drop (`make movie RHO=<key>`) and the report's force network: each reruns its drops
# with the visual dump (grains and contact forces); the campaign's drops are only read.
visual:
  interval_s: 0.002
  time_span_s: [0, null]
  colour_by: speed
  frame_rate_hz: 25
  network_drops: 10
  network_interval_s: 0.001
  loaded_excess_factor: 1.0
  early_offset_s: 0.005

# An interval for every prediction, and its coverage on four sets of drops (rule prediction_intervals).
prediction_intervals:
  confidence_levels: [0.9, 0.68]
  calibration_fraction: 0.25
  cv_plus_folds: 10
  seed: 20261222

report:
  # Studies whose analyses (impact scaling, engine comparison) the report includes, from their shipped trees.
  studies: [height_density, cross_engine]

# Beyond the paper (issue 9): a physics baseline, extrapolation, uncertainty and the noise
# floor of the chaotic drops (workflow/rules/beyond.smk). Nothing here changes the campaign,
# its train/test split or the paper-reproduction models above.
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
    # Replicate drops, relative to results_dir (the drops of studies/timestep_convergence.yaml,
    # which reproduces this table); null: none.
    members_csv: ensembles/timestep/members.csv
    reference_setting: timestep_s-1e-06
  independent_beds:
    # The same drops on a fresh bed each (config/independent_beds.yaml, `make independent-beds`),
    # relative to results_dir; compared with this campaign when its dataset exists.
    results_dir: independent_beds
