$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Configuration of the intruder-penetration workflow. SI units throughout. Every object
  rejects unknown keys, so a misspelled key is an error rather than a silently ignored one.
  Cross-field rules (min < max, windows inside a drop, ...) are checked in
  workflow/penetration/config.py.
type: object
additionalProperties: false
required: [bed, material, simulation, drop, campaign, features, models]
properties:
  results_dir:
    type: string
    default: results
    pattern: "^[A-Za-z0-9_./-]+$"
    description: folder of every artifact, relative to the working directory
  liggghts:
    type: object
    additionalProperties: false
    default: {}
    description: the LIGGGHTS binary, how it is launched (serial or MPI) and how the drops get their contact constants
    properties:
      executable:
        type: string
        default: liggghts
        pattern: "^[A-Za-z0-9_./-]+$"
        description: LIGGGHTS binary (Debian's package installs /usr/bin/liggghts)
      # No schema defaults for the two MPI keys: defaults would enter the simulation rules'
      # params (rerun triggers) and rerun every shipped drop; absent means a serial run.
      mpi_ranks:
        type: integer
        minimum: 1
        description: "MPI ranks of each LIGGGHTS run (settle and drops): 1 (or absent) runs the plain serial command; N > 1 runs `mpirun -np N` with the box split into N slabs in x (processors N 1 1), results then differ from serial ones by round-off"
      mpirun:
        type: string
        pattern: "^[A-Za-z0-9_./-]+$"
        description: "MPI launcher used when mpi_ranks > 1 (absent: mpirun, from Debian's openmpi-bin); called as `MPIRUN -np N liggghts ...`"
      # No schema default either: absent is per_contact, the constants of every drop before
      # 2026-12-21 (config.yaml sets per_type_pair since).
      hooke_constants:
        enum: [per_contact, per_type_pair]
        description: "how the drops get their Hooke constants (kn, kt, damping); per_contact (or absent): LIGGGHTS's `hooke` derives them at every contact and step (decks/contact_hooke.in); per_type_pair: computed once with the same formulas per pair of atom types (grain size classes, intruder, walls) and looked up by `hooke/stiffness` (decks/contact_hooke_table.in, penetration/simulation/contact_table.py), the same physics 1.5x faster; trajectories then differ by round-off, which the chaos of a drop amplifies. The settle always uses per_contact"
  bed:
    type: object
    additionalProperties: false
    description: "the settled bed: box, grains and when settling ends (rule settle_bed); a change reruns the settle and every drop"
    required: [box_x_m, box_y_m, grain_count, grain_density_kg_m3, grain_diameter_mean_m,
               grain_diameter_relative_spread, size_classes, insert_height_m, seed,
               ke_threshold_paper_J, ke_threshold_rest_J, check_interval_s, max_settle_time_s]
    properties:
      box_x_m: {type: number, exclusiveMinimum: 0, description: box width (walls at x = 0 and x = box_x_m)}
      box_y_m: {type: number, exclusiveMinimum: 0, description: box height (bottom wall at y = 0)}
      box_z_half_m: {type: number, exclusiveMinimum: 0, default: 0.005, description: half thickness of the 3D box that holds the single layer}
      grain_count: {type: integer, minimum: 1, description: number of grains inserted}
      grain_density_kg_m3: {type: number, exclusiveMinimum: 0, description: EPS grain density}
      grain_diameter_mean_m: {type: number, exclusiveMinimum: 0, description: mean grain diameter}
      grain_diameter_relative_spread: {type: number, minimum: 0, exclusiveMaximum: 1, description: "diameters uniform in mean_diameter x (1 +- spread)"}
      size_classes: {type: integer, minimum: 1, maximum: 50, description: "number of equally spaced, equally likely diameters that discretise the uniform distribution"}
      insert_height_m: {type: number, exclusiveMinimum: 0, description: top of the region the grains are inserted into}
      seed: {type: integer, minimum: 10001, description: "base seed; LIGGGHTS needs primes > 10000, the next primes from here are used"}
      ke_threshold_paper_J: {type: number, exclusiveMinimum: 0, description: "the paper's settled criterion KE_total < 1e-9 J"}
      ke_threshold_rest_J: {type: number, exclusiveMinimum: 0, description: "settling goes on until KE_total < this, so the bed is static"}
      check_interval_s: {type: number, exclusiveMinimum: 0, description: how often the kinetic energy is checked}
      # No schema default: absent is liggghts, how every bed was settled before 2026-12-21.
      settled_by: {enum: [liggghts, lammps], description: "the engine that settles the bed; liggghts (or absent): LIGGGHTS's settle (decks/in.settle), and under simulation.engine lammps that bed brought into LAMMPS with every digit and at rest there again (<bed>/lammps/, rule import_bed), so that the two engines' drops fall on the same grains; lammps: grains inserted at random (seeded by bed.seed) and settled in LAMMPS by the same criteria (decks/lammps/in.settle), only with simulation.engine lammps"}
      max_settle_time_s: {type: number, exclusiveMinimum: 0, description: safety cap; reaching it fails the settle}
  material:
    type: object
    additionalProperties: false
    description: "contact material of grains, intruder and walls (decks/common.in; the walls take the grains' type); a change reruns the settle and every drop"
    required: [youngs_modulus_Pa, poisson_ratio, restitution, friction, characteristic_velocity_m_s]
    properties:
      youngs_modulus_Pa: {type: number, minimum: 5.0e+6, maximum: 1.0e+9, description: "LIGGGHTS refuses < 5e+6 Pa (without soft_particles) and > 1e+9 Pa (without hard_particles) in SI units"}
      poisson_ratio: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.5, description: Poisson ratio of grains and intruder}
      restitution: {type: number, exclusiveMinimum: 0, maximum: 1, description: coefficient of normal restitution of every contact (the damping of the Hooke contact)}
      friction: {type: number, minimum: 0, description: Coulomb friction coefficient of every contact (tangential history model)}
      characteristic_velocity_m_s: {type: number, exclusiveMinimum: 0, description: reference speed from which the Hooke stiffness is derived}
  simulation:
    type: object
    additionalProperties: false
    description: time steps, gravity, trajectory output and LIGGGHTS's time-step checks of the settle and the drops
    required: [timestep_s, gravity_m_s2, output_interval_s]
    properties:
      timestep_s: {type: number, exclusiveMinimum: 0, maximum: 1.0e-4, description: "time step of the settle (and of the drops if drop_timestep_s is null)"}
      drop_timestep_s: {type: [number, "null"], exclusiveMinimum: 0, maximum: 1.0e-4, default: null, description: "time step of the drops; null = timestep_s; see results/ensembles/timestep for the convergence study"}
      gravity_m_s2: {type: number, exclusiveMinimum: 0, description: "gravitational acceleration, along -y"}
      output_interval_s: {type: number, exclusiveMinimum: 0, maximum: 5.0e-4, description: "one trajectory row per interval (at most 0.5 ms)"}
      neighbor_skin_m: {type: number, exclusiveMinimum: 0, default: 5.0e-4, description: skin distance of LIGGGHTS's neighbour lists (neighbor SKIN bin in decks/common.in)}
      timestep_limit_rayleigh_fraction: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.2, description: "largest dt / Rayleigh time of the smallest grain; checked before any job and warned by fix check/timestep/gran"}
      timestep_limit_hertz_fraction: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.2, description: "dt / Hertz time above which fix check/timestep/gran warns"}
      timestep_check_interval_s: {type: number, exclusiveMinimum: 0, default: 1.0e-3, description: interval of fix check/timestep/gran and thermo output}
      # No schema default: absent is liggghts, the engine of every drop before 2026-12-21.
      engine: {enum: [liggghts, lammps], description: "the DEM engine of the drops; liggghts (or absent): Debian's LIGGGHTS in quasi-2D (decks/in.drop); lammps: Debian's LAMMPS in true 2D (decks/lammps/, penetration/simulation/lammps.py) with LIGGGHTS's Hooke constants per pair of atom types, each drop falling on its own (drop.shared_free_fall false) on one rank; the files it writes are the same. bed.settled_by says where its bed comes from"}
  drop:
    type: object
    additionalProperties: false
    description: "the intruder, its release point and when a drop stops (rule drop); every key but capped_drops reruns every drop"
    required: [intruder_radius_m, placement, gap_m, block_time_s, stop_speed_m_s, max_blocks]
    properties:
      intruder_radius_m: {type: number, exclusiveMinimum: 0, description: "intruder radius R; its density is the drop's (campaign), so its mass is 4/3 pi R^3 rho"}
      intruder_x0_m: {type: [number, "null"], default: null, description: release x; null = box centre}
      placement: {enum: [gap, absolute], description: "gap: y0 = y_sup + R + gap_m; absolute: y0 = absolute_y0_m"}
      gap_m: {type: number, minimum: 0, description: "placement gap: clearance between the intruder's lowest point and y_sup at release"}
      absolute_y0_m: {type: number, exclusiveMinimum: 0, default: 0.116388, description: "the paper's y0"}
      block_time_s: {type: number, exclusiveMinimum: 0, description: "length of one block (the paper: 50 000 steps)"}
      stop_speed_m_s: {type: number, exclusiveMinimum: 0, description: a drop stops after a block whose mean intruder speed is below this}
      max_blocks: {type: integer, minimum: 1, description: safety cap on blocks}
      snapshot_time_s: {type: number, exclusiveMinimum: 0, default: 0.05, description: time of the mid-drop bed snapshot}
      capped_drops: {enum: [exclude, keep], default: exclude, description: whether drops that reach max_blocks enter the models}
      # No schema default: absent is false, how every drop ran before 2026-12-21 (config.yaml: true).
      shared_free_fall: {type: boolean, description: "true: the intruder's fall before its first contact is run once per bed, release point and drop settings (rule free_fall, <bed>/free_falls/<digest>/) and every drop resumes from its restart with its own density (the fall does not depend on the mass), saving ~10 % of the campaign's steps; the trajectories then differ by round-off from the first contact on; false (or absent): each drop falls on its own"}
  campaign:
    type: object
    additionalProperties: false
    description: the intruder densities of the drops and the beds they fall on (rule sample_densities)
    required: [size, density_min_kg_m3, density_max_kg_m3, seed]
    properties:
      size: {type: integer, minimum: 1, description: number of densities drawn}
      density_min_kg_m3: {type: number, exclusiveMinimum: 0, description: "lower bound of the uniform density draw, rho ~ U[min, max]"}
      density_max_kg_m3: {type: number, exclusiveMinimum: 0, description: upper bound of the uniform density draw (greater than density_min_kg_m3)}
      seed: {type: integer, minimum: 0, description: seed of the density draw (numpy default_rng)}
      extra_densities_kg_m3:
        type: array
        default: []
        items: {type: number, exclusiveMinimum: 0}
        description: densities run in addition to the drawn ones
      beds:
        default: shared
        description: >-
          which settled bed each drop falls on (workflow/penetration/simulation/beds.py): shared (one bed, the
          paper), per_drop (a freshly settled, seeded bed for every drop) or an integer K
          (K beds, drop i on bed i mod K; the models then split by bed)
        oneOf:
          - {type: string, enum: [shared, per_drop]}
          - {type: integer, minimum: 1}
  features:
    type: object
    additionalProperties: false
    description: the feature windows and the kinematic contact criterion (rule build_dataset)
    required: [windows_s, main_window_s, early_subwindow_fraction, late_subwindow_fraction, free_fall_tolerance_m]
    properties:
      windows_s:
        type: array
        minItems: 1
        items: {type: number, exclusiveMinimum: 0}
        description: feature windows T_MAX; the models are fitted at each (the window sweep)
      main_window_s: {type: number, exclusiveMinimum: 0, description: "the window T_MAX of the figures, the report and the beyond-the-paper studies (added to windows_s if missing)"}
      early_subwindow_fraction:
        type: array
        minItems: 2
        maxItems: 2
        items: {type: number, minimum: 0, maximum: 1}
        description: "sub-window of the early slope a_y (ay_early_m_s2) as fractions of T_MAX: [0.6, 0.8] gives [30, 40] ms at 50 ms"
      late_subwindow_fraction:
        type: array
        minItems: 2
        maxItems: 2
        items: {type: number, minimum: 0, maximum: 1}
        description: "sub-window of the late slope a_y (ay_late_m_s2) as fractions of T_MAX: [0.8, 1.0] gives [40, 50] ms at 50 ms"
      free_fall_tolerance_m: {type: number, exclusiveMinimum: 0, description: kinematic contact = first row departing from free fall by more than this}
  models:
    type: object
    additionalProperties: false
    description: train/test split, cross-validation and hyperparameter grids of Ridge and Random Forest (rule fit_models)
    required: [test_fraction, split_seed, cv_folds, random_state, ridge_alpha, random_forest, subsets]
    properties:
      test_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "fraction of the included drops held out for the test (of the beds, when several drops share each of several beds)"}
      split_seed: {type: integer, minimum: 0, description: seed of the train/test split (train_test_split over the sorted drop ids; GroupShuffleSplit over beds)}
      cv_folds: {type: integer, minimum: 2, description: "folds of the cross-validated grid search on the training drops (KFold; GroupKFold by bed when beds are shared by several drops)"}
      random_state: {type: integer, minimum: 0, description: "seed of the CV folds, of the Random Forest and of the permutation importances"}
      n_jobs: {type: integer, minimum: 1, default: 2, description: "worker processes of the Random Forest grid search, and the threads and cpus_per_task of each fit_models job (not a rerun trigger of fit_models)"}
      ridge_alpha:
        type: array
        minItems: 1
        items: {type: number, exclusiveMinimum: 0}
        description: grid of the Ridge regularisation strength alpha (features standardised first)
      random_forest:
        type: object
        additionalProperties: false
        required: [n_estimators, max_depth, min_samples_leaf]
        description: grid of the Random Forest search; every combination is scored by cross-validation
        properties:
          n_estimators: {type: array, minItems: 1, items: {type: integer, minimum: 1}, description: numbers of trees}
          max_depth: {type: array, minItems: 1, items: {type: [integer, "null"], minimum: 1}, description: "maximum tree depths (null: unlimited)"}
          min_samples_leaf: {type: array, minItems: 1, items: {type: integer, minimum: 1}, description: minimum numbers of drops in a leaf}
      hist_gradient_boosting:
        type: object
        additionalProperties: false
        default: {learning_rate: [0.05, 0.1], max_iter: [100, 300], max_leaf_nodes: [7, 15], min_samples_leaf: [5, 10]}
        required: [learning_rate, max_iter, max_leaf_nodes, min_samples_leaf]
        description: "grid of the histogram gradient boosting (no early stopping), a further model of the prediction-interval study (rule prediction_intervals; not a rerun trigger of fit_models)"
        properties:
          learning_rate: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}, description: shrinkage of each tree's contribution}
          max_iter: {type: array, minItems: 1, items: {type: integer, minimum: 1}, description: numbers of boosting iterations (trees)}
          max_leaf_nodes: {type: array, minItems: 1, items: {type: [integer, "null"], minimum: 2}, description: "maximum leaves of a tree (null: unlimited)"}
          min_samples_leaf: {type: array, minItems: 1, items: {type: integer, minimum: 1}, description: minimum numbers of drops in a leaf}
      gaussian_process:
        type: object
        additionalProperties: false
        default: {length_scales: [shared, per_feature]}
        required: [length_scales]
        description: "grid of the Gaussian process (amplitude x RBF + white noise on the standardised features; the kernel's hyperparameters fitted by maximum marginal likelihood), a further model of the prediction-interval study"
        properties:
          length_scales: {type: array, minItems: 1, uniqueItems: true, items: {type: string, enum: [shared, per_feature]}, description: "one RBF length scale for all features, or one per feature (automatic relevance determination)"}
      k_nearest_neighbours:
        type: object
        additionalProperties: false
        default: {n_neighbors: [3, 5, 8, 12], weights: [uniform, distance]}
        required: [n_neighbors, weights]
        description: "grid of k-nearest neighbours on the standardised features, the floor among the further models of the prediction-interval study"
        properties:
          n_neighbors: {type: array, minItems: 1, items: {type: integer, minimum: 1}, description: "numbers of neighbours k (at most the training drops of the smallest fit: a CV+ fold of an extrapolation's training set)"}
          weights: {type: array, minItems: 1, uniqueItems: true, items: {type: string, enum: [uniform, distance]}, description: "how the neighbours' labels are averaged: equally, or by inverse distance"}
      subsets:
        type: object
        minProperties: 1
        description: "the feature-subset study at the main window (the paper's Sec. 4.1): each named subset is refitted with the main fit's hyperparameters and retuned"
        additionalProperties:
          type: array
          minItems: 1
          items: {type: string}
          description: "the feature columns of one subset, keyed by its name; each a feature of the registry (vocabulary.FEATURES: y_m, vy_m_s, vx_m_s, dx_m, ay_early_m_s2, ay_late_m_s2), checked before any job"
  figures:
    type: object
    additionalProperties: false
    default: {}
    description: how the figures are drawn
    properties:
      dpi: {type: integer, minimum: 50, maximum: 600, default: 150, description: resolution of the PNG figures (and of any rasterised part of the PDFs)}
      schematic_density: {type: [string, number], default: max, description: "drop drawn in the schematic: 'max', 'min' or a density in kg/m^3 (the campaign drop nearest to it)"}
  visual:
    type: object
    additionalProperties: false
    default: {}
    description: "seeing a drop: its visual run (the drop again with every grain and contact force dumped, penetration/simulation/visual.py), the movie and ParaView/OVITO files of `make movie RHO=<key>`, and the force network of the report's force-chain section"
    properties:
      interval_s: {type: number, exclusiveMinimum: 0, default: 0.002, description: "time between the frames of a movie and its ParaView/OVITO files (s; a whole number of drop time steps)"}
      time_span_s:
        type: array
        items: {type: [number, "null"], minimum: 0}
        minItems: 2
        maxItems: 2
        default: [0, null]
        description: "[start, end] of the frames a movie and its ParaView/OVITO files keep (s since the release; null: to the drop's end); the run dumps the whole drop"
      colour_by: {type: string, enum: [speed, force], default: speed, description: "what colours the grains of a movie: their speed, or the sum of the contact forces on them"}
      frame_rate_hz: {type: number, exclusiveMinimum: 0, default: 25, description: frames per second of a movie}
      network_drops: {type: integer, minimum: 2, default: 10, description: "drops of the force-network section: the campaign's lightest and heaviest and the rest evenly spread over the densities in between, each run again with the visual dump"}
      network_interval_s: {type: number, exclusiveMinimum: 0, default: 0.001, description: "time between the frames of the force-network statistics (s)"}
      loaded_excess_factor: {type: number, exclusiveMinimum: 0, default: 1.0, description: "a contact is loaded when its force exceeds that of the same pair at rest by this many times the bed's mean contact force at rest (penetration/analysis/force_network.py)"}
      early_offset_s: {type: number, minimum: 0, default: 0.005, description: "the force-chain figure's first instant: this long after the first contact (s)"}
  prediction_intervals:
    type: object
    additionalProperties: false
    default: {}
    description: "an interval for every prediction of every model (split conformal and CV+ through MAPIE, the quantile forest's and the Gaussian process's own), its coverage on the test drops, under the repeated K-fold of beyond.uncertainty, on the independent beds and in the extrapolation of beyond.extrapolation (rule prediction_intervals)"
    properties:
      confidence_levels: {type: array, minItems: 1, uniqueItems: true, items: {type: number, minimum: 0.5, exclusiveMaximum: 1}, default: [0.9, 0.68], description: "nominal coverages of the intervals, the highest the report's headline; at least 0.5, where the ends of a CV+ (jackknife+) interval cannot cross"}
      calibration_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.25, description: "split conformal: the share of the training drops held out to calibrate (the model is fitted on the rest)"}
      cv_plus_folds: {type: integer, minimum: 2, default: 10, description: "CV+: the folds of the training drops whose out-of-fold residuals calibrate (at most the training drops of the smallest fit)"}
      seed: {type: integer, minimum: 0, default: 20261222, description: "seed of the calibration split, of the CV+ folds and of the bootstrap of the models' table"}
  report:
    type: object
    additionalProperties: false
    default: {}
    description: what the campaign's report includes beyond the campaign
    properties:
      studies:
        type: array
        uniqueItems: true
        default: []
        items: {type: string, pattern: "^[a-z][a-z0-9_]*$"}
        description: "studies (studies/<name>.yaml) whose analyses' sections the report includes (impact_scaling, engine_comparison: publish/study_report.py STUDY_SECTIONS), read from their trees under results_dir/studies/<name>/ (`make study NAME=<name>`); a study whose tree is not there is left out"
  beyond:
    type: object
    additionalProperties: false
    default: {}
    description: studies beyond the paper (issue 9); none of it changes the campaign or its models
    properties:
      kd:
        type: object
        additionalProperties: false
        default: {}
        description: the Katsuragi-Durian physics baseline (workflow/penetration/learning/katsuragi_durian.py)
        properties:
          ell_grid_m_s2:
            type: object
            additionalProperties: false
            default: {min: 2.0, max: 40.0, count: 25}
            required: [min, max, count]
            properties:
              min: {type: number, exclusiveMinimum: 0, description: smallest ell of the grid}
              max: {type: number, exclusiveMinimum: 0, description: "largest ell of the grid (at least min)"}
              count: {type: integer, minimum: 1, description: number of grid points (numpy geomspace)}
            description: log-spaced grid of the Katsuragi-Durian bed constant ell = k/c (m/s^2)
          profile_step_s: {type: number, exclusiveMinimum: 0, default: 1.0e-3, description: RK4 step of the per-drop trajectory fits}
          integration_step_s: {type: number, exclusiveMinimum: 0, default: 5.0e-4, description: RK4 step of the predictions}
          max_time_s: {type: number, exclusiveMinimum: 0, default: 2.0, description: a predicted intruder still moving after this is reported as not stopped}
          deceleration_features:
            type: array
            minItems: 1
            default: [ay_early_m_s2, ay_late_m_s2]
            items: {enum: [ay_early_m_s2, ay_late_m_s2]}
            description: sub-window slopes the per-drop drag is inferred from (the training error picks one)
      extrapolation:
        type: object
        additionalProperties: false
        default: {}
        description: trained on the light drops, tested on the heavy ones and on extra drops outside the campaign's range
        properties:
          train_below_kg_m3: {type: number, exclusiveMinimum: 0, default: 30.0, description: the campaign drops below this density train the models; those at or above it test them}
          densities_kg_m3:
            type: array
            default: []
            items: {type: number, exclusiveMinimum: 0}
            description: extra drops outside the campaign, an extrapolation test set only
      uncertainty:
        type: object
        additionalProperties: false
        default: {}
        description: "intervals of every score: paired bootstrap of the test drops, repeated K-fold over all drops, learning curve"
        properties:
          seed: {type: integer, minimum: 0, default: 20260109, description: "seed of the bootstrap resamples, of the repeated K-fold (repeat r uses seed + r) and of the learning-curve draws"}
          confidence: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.95, description: central probability of every interval reported}
          bootstrap_resamples: {type: integer, minimum: 10, default: 1000, description: "paired resamples of the test drops (bootstrap_test) and of the twin drops (independent_beds)"}
          kfold_repeats: {type: integer, minimum: 1, default: 10, description: "repeats of the K-fold over all drops, each reshuffled (repeated_kfold, noise_floor, independent_beds)"}
          kfold_splits: {type: integer, minimum: 2, default: 5, description: folds of each repeat (also of the learning-curve splits)}
          learning_curve_sizes:
            type: array
            minItems: 1
            default: [20, 30, 40, 50, 60, 70, 80]
            items: {type: integer, minimum: 2}
            description: "numbers of training drops of the learning curve (nested draws; sizes above a split's training drops are skipped)"
          learning_curve_repeats: {type: integer, minimum: 1, default: 2, description: "learning-curve splits: the first this many repeats of the repeated K-fold (x kfold_splits folds)"}
      noise_floor:
        type: object
        additionalProperties: false
        default: {}
        description: "the noise floor of the chaotic drops, from replicate drops (the shipped table, which studies/noise_floor.yaml reproduces)"
        properties:
          members_csv: {type: [string, "null"], default: ensembles/timestep/members.csv, description: "replicate drops, one row per drop (label, features, setting), relative to results_dir; used when the file exists; null: no noise floor"}
          reference_setting: {type: string, default: timestep_s-1e-06, description: the ensemble setting used (column 'setting')}
      independent_beds:
        type: object
        additionalProperties: false
        default: {}
        description: the comparison of this campaign with the independent-bed campaign (a fresh bed under every drop)
        properties:
          results_dir: {type: [string, "null"], default: independent_beds, pattern: "^[A-Za-z0-9_./-]+$", description: "results of the independent-bed campaign (config/independent_beds.yaml) relative to results_dir; compared with this campaign when its dataset exists; null: no comparison"}
