$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  A study: drops that differ in chosen config values (its factors), on the campaign's config.
  SI units throughout; every object rejects unknown keys. A factor is a dotted config key
  (drop.gap_m, material.friction, ...) or the intruder density, density_kg_m3, which is not a
  config key but each drop's own. Checked in workflow/penetration/study.py.
type: object
additionalProperties: false
required: [description, factors]
$defs:
  number_list:
    type: array
    minItems: 1
    items: {type: number}
  # The levels of a key with named choices (an enum of the config schema, e.g.
  # liggghts.hooke_constants): its names.
  name_list:
    type: array
    minItems: 1
    items: {type: string, pattern: "^[a-z][a-z0-9]*(_[a-z0-9]+)*$"}
  # The levels of a key that is true or false (e.g. drop.shared_free_fall).
  boolean_list:
    type: array
    minItems: 1
    items: {type: boolean}
  range:
    type: object
    additionalProperties: false
    required: [start, stop, count]
    properties:
      start: {type: number, description: first level}
      stop: {type: number, description: last level (included)}
      count: {type: integer, minimum: 1, description: number of levels}
properties:
  description:
    type: string
    minLength: 1
    description: what the study asks, one sentence (it heads the study's report section)
  base:
    type: object
    default: {}
    description: config overrides shared by every drop of the study, merged onto config.yaml (sections as in config.yaml)
  factors:
    type: array
    minItems: 1
    description: the varied values, in the order their labels appear in a drop's key
    items:
      type: object
      additionalProperties: false
      required: [key, label]
      oneOf:
        - required: [values]
        - required: [linear]
        - required: [log]
        - required: [random]
      properties:
        key:
          type: string
          pattern: "^(density_kg_m3|[a-z_]+\\.[A-Za-z0-9_]+)$"
          description: "density_kg_m3, or a dotted config key such as drop.gap_m"
        label:
          type: string
          pattern: "^[a-z][a-z0-9]*$"
          description: short name of the factor in drop keys and tables (e.g. gap, rho)
        values:
          description: the levels as listed (numbers, the names of a key with named choices, or true and false)
          oneOf: [{$ref: "#/$defs/number_list"}, {$ref: "#/$defs/name_list"}, {$ref: "#/$defs/boolean_list"}]
        linear: {$ref: "#/$defs/range", description: count levels evenly spaced from start to stop}
        log: {$ref: "#/$defs/range", description: count levels evenly spaced in log from start to stop (both > 0)}
        random:
          type: object
          additionalProperties: false
          required: [low, high, count, seed]
          description: count levels drawn uniformly from [low, high) with the seed
          properties:
            low: {type: number}
            high: {type: number}
            count: {type: integer, minimum: 1}
            seed: {type: integer, minimum: 0}
  design:
    type: object
    additionalProperties: false
    default: {kind: full_factorial}
    description: which combinations of the levels are dropped
    required: [kind]
    properties:
      kind:
        enum: [full_factorial, table]
        description: "full_factorial: every combination; table: the rows listed"
      rows:
        type: array
        minItems: 1
        description: >-
          kind table: one mapping of factor label to value per drop; a list of values stands for
          each of them (a row of lists is every combination of its lists), and the optional key
          dx gives the row's own release shifts in micrometres, in place of replicates
        items:
          type: object
          additionalProperties:
            oneOf:
              - {type: number}
              - {type: string}
              - {type: boolean}
              - {type: array, minItems: 1, uniqueItems: true, items: {type: number}}
              - {type: array, minItems: 1, uniqueItems: true, items: {type: string}}
              - {type: array, minItems: 1, uniqueItems: true, items: {type: boolean}}
  twins:
    type: object
    additionalProperties: false
    required: [factors]
    description: >-
      pair every drop with its twin: the same drop with these factors at the base config's value
      (a bed.seed factor: the same density on the campaign's bed); the comparison then gives the
      paired differences with a bootstrap interval
    properties:
      factors:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string}
        description: labels of the factors the twin takes from the base config (never the density)
  analyses:
    type: array
    uniqueItems: true
    default: []
    description: >-
      analyses beyond the comparison every study gets; impact_scaling (a study with a
      drop.gap_m factor): the depth and stopping-time scaling laws and the Katsuragi-Durian
      bed constant per height (penetration/learning/impact_scaling.py); engine_comparison (a
      study with a simulation.engine factor): the same drops in two engines, paired, the paper's
      models trained on one engine and tested on the other, the cost per drop
      (penetration/learning/engine_comparison.py)
    items: {enum: [impact_scaling, engine_comparison]}
  replicates:
    type: object
    additionalProperties: false
    default: {release_x_offsets_um: [0]}
    description: each drop again with the release point shifted in x (the chaos ensemble)
    properties:
      release_x_offsets_um:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number}
        description: shifts of the release point from the box centre, micrometres
